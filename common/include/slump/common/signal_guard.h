#pragma once

// SIGINT, SIGTERM and SIGUSR1 during a long run: while a SignalGuard lives,
// these signals are caught instead of killing the process (the previous
// handlers are restored when it goes); SIGUSR1 because it is the one that
// mpirun forwards to its ranks. The run polls received() between its steps,
// writes a checkpoint and stops with exit code 4 (slump::exit_interrupted),
// so that running the same input again resumes it.

namespace slump
{
  class SignalGuard
  {
  public:
    SignalGuard();
    ~SignalGuard();
    SignalGuard(const SignalGuard &)            = delete;
    SignalGuard &operator=(const SignalGuard &) = delete;

    /// The last signal received since the guard was made, 0 if none.
    int received() const;
  };
} // namespace slump
