#pragma once

// The record in which both solvers keep a resumable state: a typed,
// versioned container of named fields (numbers, counts, lists of numbers,
// byte strings) with the fingerprint of the input that produced it.
//
// File layout: an 8-byte magic naming the producer ("SLUMPFEM",
// "SLUMPDEM"), a uint32 format version, a uint64 payload length, the
// CRC-32 of the payload, the payload (the fingerprint, then the fields,
// each with its name and type). The file is written through a temporary
// file and a rename, so an interrupted write leaves the previous one. A
// reader refuses (slump::BadInput, exit code 2) a file of another producer
// or version, a truncated one (length), a corrupted one (checksum) and a
// field that is missing or of another type, naming the file and the field:
// a damaged state is never resumed.

#include <slump/common/fingerprint.h>

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace slump
{
  class CheckpointRecord
  {
  public:
    /// @p magic: 8 characters naming the producer; @p version: the format
    /// version of what the producer stores.
    CheckpointRecord(const std::string &magic, std::uint32_t version);

    /// The input the state belongs to.
    Fingerprint fingerprint;

    void set(const std::string &name, double value);
    void set(const std::string &name, std::uint64_t value);
    void set(const std::string &name, const std::vector<double> &values);
    void set_bytes(const std::string &name, const std::string &bytes);

    bool has(const std::string &name) const;
    /// The field @p name; throws BadInput naming the record's file and the
    /// field when it is missing or of another type.
    double                     real(const std::string &name) const;
    std::uint64_t              count(const std::string &name) const;
    const std::vector<double> &reals(const std::string &name) const;
    const std::string         &bytes(const std::string &name) const;

    /// The whole record (header, checksum, payload), and back. @p source
    /// names the bytes in error messages (the file).
    std::string             to_bytes() const;
    static CheckpointRecord from_bytes(const std::string  &bytes,
                                       const std::string  &source,
                                       const std::string  &magic,
                                       const std::uint32_t version);

    /// Write atomically; throws RunFailure when the file cannot be written.
    void write(const std::string &file_name) const;
    /// Read @p file_name; throws BadInput (see above).
    static CheckpointRecord read(const std::string  &file_name,
                                 const std::string  &magic,
                                 const std::uint32_t version);

    /// CRC-32 of @p bytes (the checksum of the record; also used for the
    /// files a checkpoint keeps beside its record).
    static std::uint32_t checksum(const std::string &bytes);

  private:
    using Value
      = std::variant<double, std::uint64_t, std::vector<double>, std::string>;
    template <typename T> const T &get(const std::string &name) const;

    std::string                  magic;
    std::uint32_t                version;
    std::string                  source; // the file read, for messages
    std::map<std::string, Value> fields;
  };
} // namespace slump
