// Benchmark of the contact-dynamics solver: rain about 4,200 disks
// (diameters uniform in [4, 6] mm, e = 0.1, mu = 0.5) into a box 92 mean
// diameters wide (the largest series-B column, 2 R0 = 92 d), let them
// settle, then, for every NSGS kernel this build and processor have (the
// scalar one first, as the baseline) on 1 and 2 threads:
//   - steps of the settled packing with the default solver: ms per step
//     split into detection (rough list + assembly), solve and update;
//   - the NSGS loop alone on a copy of the settled problem: one long solve
//     of many sweeps (the default checks: first after 2 sweeps, then every
//     10), the speed a dense step sees, and the best of many short blocks;
//   - the cost of the two-thread synchronisation (a problem of one contact
//     per block: the sweep is nothing but the synchronisation) and the
//     balance of the blocks.
// The variants are interleaved over rounds and each figure is the best
// round (medians over steps for the settled packing), so that a shared
// machine's noise hits all of them alike; the load average is printed,
// and the round trip of a cache line between two threads, which decides
// whether two threads pay on a virtual machine.
//
//   benchmark_dem_nsgs [N_DISKS] [SETTLE_TIME_S] [MEASURED_STEPS] [PACKING]
//                      [STRIPS]
//
// With PACKING (a file name), the settled packing is read from that
// checkpoint if it exists, and written to it otherwise, so that repeated
// measurements skip the settling (a packing settled with other STRIPS is
// a different one: the strips set the sweep order). STRIPS: the solver's
// Solver/Strips (default: its default). Built with the project (target
// benchmark_dem_nsgs), not run by ctest.

#include <slump/dem/nsgs.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/simulation.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using namespace slump::dem;

namespace
{
  using Clock = std::chrono::steady_clock;

  double since(const Clock::time_point t0)
  {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  double median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0. : v[v.size() / 2];
  }

  std::string load_average()
  {
    std::ifstream in("/proc/loadavg");
    double        a = 0., b = 0., c = 0.;
    in >> a >> b >> c;
    char text[64];
    std::snprintf(text, sizeof(text), "load average %.2f %.2f %.2f", a, b, c);
    return text;
  }

  // The round trip of a cache line between two threads: one writes an odd
  // count, the other answers with the next even one, for 20 ms; the best
  // of 5 such runs, ns per round trip. What a two-thread sweep pays per
  // exchange (a claim, a phase barrier, a body of an interface): on a
  // virtual machine it depends on where the host puts the two virtual
  // cores (80-100 ns in one placement and 290-420 ns in another on the
  // Zen 5 machine of doc/dem.md), and with it whether two threads pay.
  // With one core (or another process on the second) each exchange waits
  // for a time slice, and the figure shows it (millions of ns).
  double core_round_trip_ns()
  {
    struct alignas(64) Line
    {
      std::atomic<long> count{0};
    };
    constexpr long done = -1;
    double         best = 1e30;
    for (unsigned run = 0; run < 5; ++run)
    {
      Line        line;
      std::thread other(
        [&]
        {
          for (long i = 1;; ++i)
          {
            long c;
            while ((c = line.count.load(std::memory_order_acquire)) != 2 * i - 1
                   && c != done)
            {
            }
            if (c == done)
              return;
            line.count.store(2 * i, std::memory_order_release);
          }
        });
      const auto t0 = Clock::now();
      long       i  = 1;
      // (the clock read every 16 round trips, so it adds next to nothing)
      for (; i % 16 != 1 || since(t0) < 0.02; ++i)
      {
        line.count.store(2 * i - 1, std::memory_order_release);
        while (line.count.load(std::memory_order_acquire) != 2 * i)
        {
        }
      }
      best = std::min(best, 1e9 * since(t0) / double(i - 1));
      line.count.store(done, std::memory_order_release);
      other.join();
    }
    return best;
  }

  /// The load average and the core-to-core round trip, for the figures
  /// printed before them.
  std::string machine_state()
  {
    char text[48];
    std::snprintf(text,
                  sizeof(text),
                  ", core-to-core round trip %.0f ns",
                  core_round_trip_ns());
    return load_average() + text;
  }

  std::string processor()
  {
    std::ifstream in("/proc/cpuinfo");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("model name", 0) == 0)
        return line.substr(line.find(':') + 2);
    return "unknown processor";
  }

  // One kernel on a number of threads.
  struct Variant
  {
    Kernel      kernel;
    unsigned    threads;
    std::string name() const
    {
      return kernel_name(kernel) + ", " + std::to_string(threads)
             + (threads > 1 ? " threads" : " thread ");
    }
  };

  // Medians over the steps of the settled packing, ms.
  struct StepFigures
  {
    std::vector<double> detection, solve, update, total;
    double              sweeps = 0., steps = 0.;
  };

  void settled_steps(Simulation    &sim,
                     const Variant &v,
                     unsigned       steps,
                     StepFigures   &f)
  {
    sim.parameters().solver.kernel  = v.kernel;
    sim.parameters().solver.threads = v.threads;
    for (unsigned k = 0; k < steps; ++k)
    {
      const RunStatistics a = sim.statistics();
      sim.step();
      const RunStatistics &b = sim.statistics();
      f.detection.push_back(1e3 * (b.detection_time - a.detection_time));
      f.solve.push_back(1e3 * (b.solve_time - a.solve_time));
      f.update.push_back(1e3 * (b.update_time - a.update_time));
      f.total.push_back(f.detection.back() + f.solve.back() + f.update.back());
      f.sweeps += b.sweeps - a.sweeps;
      f.steps += 1.;
    }
  }

  // The NSGS loop alone on a copy of a problem: seconds per sweep of one
  // solve of `sweeps` sweeps with the default checks (first after 2, then
  // every 10; never converged), and the two-thread counters of the solve.
  double long_solve(const ContactSet     &problem,
                    const SlotVelocities &slots,
                    const Variant        &v,
                    unsigned              sweeps,
                    ThreadStatistics     &threads,
                    bool                  backoff = true)
  {
    ContactSet       c = problem;
    SlotVelocities   s = slots;
    NsgsSolver       solver;
    SolverParameters p;
    p.kernel         = v.kernel;
    p.threads        = v.threads;
    p.tolerance      = 0.; // never converged
    p.max_sweeps     = sweeps;
    p.thread_backoff = backoff;
    Rng        rng(1);
    const auto t0 = Clock::now();
    solver.solve(c, s, p, rng);
    const double t = since(t0) / sweeps;
    threads        = solver.thread_statistics();
    return t;
  }

  // The best of `blocks` solves of 10 sweeps (one check, at the end; the
  // second thread joins only after a check, so this is one thread's best).
  double short_blocks(const ContactSet     &problem,
                      const SlotVelocities &slots,
                      const Kernel          kernel,
                      unsigned              blocks)
  {
    ContactSet       c = problem;
    SlotVelocities   s = slots;
    NsgsSolver       solver;
    SolverParameters p;
    p.kernel      = kernel;
    p.threads     = 1;
    p.tolerance   = 1e-300;
    p.max_sweeps  = 10;
    p.first_check = 10;
    Rng    rng(1);
    double best = 1e30;
    for (unsigned k = 0; k < blocks; ++k)
    {
      const auto t0 = Clock::now();
      solver.solve(c, s, p, rng);
      best = std::min(best, since(t0) / 10.);
    }
    return best;
  }

  // A problem of two far-apart pairs of disks, one pair in each of the
  // interiors of two strips: its two-thread sweep is the synchronisation
  // alone. The two pairs and the four idle slots lie in cache lines of
  // their own (slots 0-1, 6-7 and 10, 12, 14, 16; the others unused), as in
  // a simulation.
  void synchronisation_problem(ContactSet &c, SlotVelocities &v)
  {
    v.assign(18, BodySlot{0., 0., 0., 0.});
    for (const unsigned b : {0u, 1u, 6u, 7u})
      v[b].inv_mass = 1.;
    v[1].vy = -1.;
    v[7].vy = -1.;
    c.clear(true, SweepTasks{2}, {10, 12, 14, 16});
    const BodyLever lever{0.5, 0.};
    for (unsigned block = 0; block < 2; ++block)
    {
      c.begin_segment(block, 0);
      c.push_back(6 * block,
                  6 * block + 1,
                  block,
                  0.,
                  1.,
                  0.5,
                  0.5,
                  0.,
                  0.,
                  0.5,
                  0.,
                  0.,
                  lever,
                  lever);
      c.end_segment();
    }
  }

  // The tasks of a problem: contacts of the interiors of the strips, of
  // the interfaces and of the remainder; and the speed-up two threads would
  // give if the synchronisation cost nothing and each phase split evenly
  // but for its largest task.
  std::string describe_blocks(const ContactSet &c)
  {
    const SweepTasks     &tasks = c.tasks;
    std::vector<unsigned> n(tasks.size(), 0);
    for (const ContactSegment &s : c.segments)
      n[s.block] += s.end - s.begin;
    double   two = 0.;
    unsigned in_phase[SweepTasks::n_phases], largest = 0, smallest = ~0u;
    for (unsigned p = 0; p < SweepTasks::n_phases; ++p)
    {
      unsigned sum = 0, most = 0;
      for (unsigned t = tasks.phase_begin(p); t < tasks.phase_begin(p + 1); ++t)
      {
        sum += n[t];
        most = std::max(most, n[t]);
        if (p == 0)
        {
          largest  = std::max(largest, n[t]);
          smallest = std::min(smallest, n[t]);
        }
      }
      in_phase[p] = sum;
      two += std::max(0.5 * sum, double(most));
    }
    const double total = c.size();
    char         text[320];
    std::snprintf(text,
                  sizeof(text),
                  "%u strips: interiors %u contacts (%u to %u per strip), "
                  "interfaces %u + %u (%.1f %%), remainder %u: at most "
                  "%.2fx on two threads",
                  tasks.strips,
                  in_phase[0],
                  smallest,
                  largest,
                  in_phase[1],
                  in_phase[2],
                  100. * (in_phase[1] + in_phase[2]) / total,
                  in_phase[3],
                  total / two);
    return text;
  }
} // namespace

int
main(int argc, char **argv)
{
  const unsigned    n       = argc > 1 ? std::atoi(argv[1]) : 4200;
  const double      settle  = argc > 2 ? std::atof(argv[2]) : 1.5;
  const unsigned    steps   = argc > 3 ? std::atoi(argv[3]) : 300;
  const std::string packing = argc > 4 ? argv[4] : "";
  const unsigned    strips  = argc > 5 ? std::atoi(argv[5]) : 0;

  std::vector<Variant> variants;
  std::string          kernels;
  for (const Kernel k : available_kernels())
    kernels += (kernels.empty() ? "" : ", ") + kernel_name(k);
  std::vector<Kernel> order = available_kernels();
  std::reverse(order.begin(), order.end()); // scalar first: the baseline
  for (const Kernel k : order)
    for (const unsigned t : {1u, 2u})
      variants.push_back({k, t});
  std::printf("processor: %s; NSGS kernels this build and processor have: "
              "%s (each measured below)%s\n",
              processor().c_str(),
              kernels.c_str(),
              kernel_available(Kernel::avx512)
                ? ""
                : (kernel_available(Kernel::avx2)
                     ? "; AVX-512 not measurable here"
                     : "; AVX2 and AVX-512 not measurable here"));
  std::printf("start: %s\n", machine_state().c_str());

  RainBoxParameters box;
  box.n_disks = n;
  box.width   = 92 * 0.005;
  Rng                  placement(2024);
  SimulationParameters p;
  p.law.normal_law  = NormalLaw::restitution;
  p.law.restitution = 0.1;
  p.law.friction = p.law.wall_friction = 0.5;
  if (strips > 0) // else the default
    p.solver.strips = strips;
  Simulation sim(make_rain_box(box, placement), p);

  const auto start = Clock::now();
  bool       read  = false;
  if (!packing.empty() && std::ifstream(packing).good())
  {
    sim.read_checkpoint(packing);
    read = true;
    std::printf("settled packing read from %s (t = %.2f s)\n",
                packing.c_str(),
                sim.time());
  }
  while (sim.time() < settle)
  {
    sim.step();
    if (sim.step_number() % 2500 == 0)
      std::printf("settling: t = %.2f s, kinetic energy %.3g J/m, "
                  "contacts %u, sweeps %u\n",
                  sim.time(),
                  sim.system().disks.kinetic_energy(),
                  sim.last_step().contacts,
                  sim.last_step().sweeps);
  }
  if (!read)
  {
    const RunStatistics &s = sim.statistics();
    std::printf("%u disks settled over %.2f s simulated (%lu steps) in "
                "%.1f s wall (%s): %.1f sweeps/step\n",
                n,
                sim.time(),
                (unsigned long)s.steps,
                since(start),
                nsgs_description(p.solver).c_str(),
                double(s.sweeps) / s.steps);
    if (!packing.empty())
      sim.write_checkpoint(packing);
  }

  // Settled steps, the variants interleaved over five rounds.
  std::printf("\nSettled packing, default solver (Quad %.4g, first check "
              "after %u sweeps, then every %u), medians over %u steps per "
              "variant in 5 interleaved rounds, ms:\n",
              p.solver.tolerance,
              p.solver.first_check,
              p.solver.check_interval,
              steps);
  std::vector<StepFigures> step_figures(variants.size());
  for (const Variant &v : variants)
    settled_steps(sim, v, 20, step_figures[0]); // warm-up
  step_figures.assign(variants.size(), StepFigures());
  for (unsigned round = 0; round < 5; ++round)
    for (std::size_t k = 0; k < variants.size(); ++k)
      settled_steps(sim, variants[k], (steps + 4) / 5, step_figures[k]);
  for (std::size_t k = 0; k < variants.size(); ++k)
  {
    const StepFigures &f = step_figures[k];
    std::printf("  %-17s step %.3f ms (detection %.3f, solve %.3f, update "
                "%.3f), %.2f sweeps/step, %u contacts\n",
                variants[k].name().c_str(),
                median(f.total),
                median(f.detection),
                median(f.solve),
                median(f.update),
                f.sweeps / f.steps,
                sim.last_step().contacts);
  }
  std::printf("  (%s)\n", machine_state().c_str());

  // The NSGS loop alone.
  const ContactSet     problem = sim.contacts();
  const SlotVelocities slots   = sim.slot_velocities();
  const unsigned       sweeps  = 10000;
  std::printf("\nNSGS loop alone on the settled problem (%zu contacts): one "
              "solve of %u sweeps per variant and round (checks after 2 "
              "sweeps, then every 10), best of 3 interleaved rounds; and "
              "the best of 300 blocks of 10 sweeps on one thread:\n",
              problem.size(),
              sweeps);
  std::printf("  %s\n", describe_blocks(problem).c_str());
  std::vector<double>           best(variants.size(), 1e30);
  std::vector<ThreadStatistics> stats(variants.size());
  for (unsigned round = 0; round < 3; ++round)
    for (std::size_t k = 0; k < variants.size(); ++k)
    {
      ThreadStatistics t;
      const double     s = long_solve(problem, slots, variants[k], sweeps, t);
      if (s < best[k])
      {
        best[k]  = s;
        stats[k] = t;
      }
    }
  double scalar_rate = 0.;
  for (std::size_t k = 0; k < variants.size(); ++k)
  {
    const Variant &v    = variants[k];
    const double   rate = problem.size() / best[k];
    if (v.kernel == Kernel::scalar && v.threads == 1)
      scalar_rate = rate;
    const double one = k > 0 && v.threads == 2 ? best[k - 1] : best[k];
    std::printf("  %-17s %.1f us/sweep, %.3g contact updates/s (%.2fx the "
                "scalar kernel on 1 thread",
                v.name().c_str(),
                1e6 * best[k],
                rate,
                rate / scalar_rate);
    if (v.threads == 2)
    {
      std::printf("; %.2fx its 1 thread; %s",
                  one / best[k],
                  thread_report(stats[k]).c_str());
    }
    else
      std::printf("; best short block %.1f us/sweep",
                  1e6 * short_blocks(problem, slots, v.kernel, 300));
    std::printf(")\n");
  }
  std::printf("  (%s)\n", machine_state().c_str());

  // The partitions of the disks into strips (a rough-list rebuild each):
  // the spatial one into 2, 4, 8 and 16 strips and METIS's into the default
  // number, their tasks, the rebuild's detection time, and the loop on one
  // and two threads for every kernel.
  {
    const unsigned default_strips = SolverParameters().strips;
    std::printf("\nPartitions of the settled packing (a rebuild each; the "
                "loop as above, best of 3 rounds):\n");
    struct Case
    {
      std::string         name;
      Partition           partition;
      unsigned            strips;
      ContactSet          problem;
      SlotVelocities      slots;
      double              rebuild_ms = 0.;
      std::vector<double> best;
    };
    std::vector<Case> cases;
    for (const unsigned k : {2u, 4u, 8u, 16u})
      cases.push_back({"spatial " + std::to_string(k),
                       Partition::spatial,
                       k,
                       {},
                       {},
                       0.,
                       {}});
    cases.push_back({"metis " + std::to_string(default_strips),
                     Partition::metis,
                     default_strips,
                     {},
                     {},
                     0.,
                     {}});
    for (Case &c : cases)
      c.best.assign(variants.size(), 1e30);
    // A step without and with a rebuild, 20 of each, interleaved: the
    // rebuild's cost is the difference of the minima.
    double plain_ms = 1e30;
    for (unsigned k = 0; k < 20; ++k)
      for (Case &c : cases)
      {
        sim.parameters().solver.partition = c.partition;
        sim.parameters().solver.strips    = c.strips;
        sim.parameters().solver.kernel    = available_kernels().front();
        sim.step(); // rebuilds the list for this case's strips
        for (const bool rebuild : {false, true})
        {
          if (rebuild)
            sim.invalidate_contacts();
          const RunStatistics a = sim.statistics();
          sim.step();
          const double ms
            = 1e3 * (sim.statistics().detection_time - a.detection_time);
          if (rebuild)
            c.rebuild_ms = k == 0 ? ms : std::min(c.rebuild_ms, ms);
          else
            plain_ms = std::min(plain_ms, ms);
        }
        c.problem = sim.contacts();
        c.slots   = sim.slot_velocities();
      }
    for (unsigned round = 0; round < 3; ++round)
      for (Case &c : cases)
        for (std::size_t k = 0; k < variants.size(); ++k)
        {
          ThreadStatistics ts;
          c.best[k]
            = std::min(c.best[k],
                       long_solve(c.problem, c.slots, variants[k], sweeps, ts));
        }
    for (const Case &c : cases)
    {
      std::printf("  %-10s %s; a rebuild costs %.2f ms (detection of a "
                  "step with one, best of 20, %.2f ms, without %.2f)\n",
                  c.name.c_str(),
                  describe_blocks(c.problem).c_str(),
                  c.rebuild_ms - plain_ms,
                  c.rebuild_ms,
                  plain_ms);
      for (std::size_t k = 0; k + 1 < variants.size(); k += 2)
        std::printf("    %-7s %.1f us/sweep on 1 thread, %.1f on 2 (%.2fx)\n",
                    kernel_name(variants[k].kernel).c_str(),
                    1e6 * c.best[k],
                    1e6 * c.best[k + 1],
                    c.best[k] / c.best[k + 1]);
    }
    std::printf("  (%s)\n", machine_state().c_str());
    sim.parameters().solver.partition = Partition::spatial;
    sim.parameters().solver.strips    = p.solver.strips;
  }

  // The synchronisation alone.
  {
    ContactSet     c;
    SlotVelocities v;
    synchronisation_problem(c, v);
    double t1 = 1e30, t2 = 1e30;
    for (unsigned round = 0; round < 3; ++round)
    {
      ThreadStatistics t;
      t1 = std::min(t1, long_solve(c, v, {Kernel::scalar, 1}, 200000, t));
      t2
        = std::min(t2, long_solve(c, v, {Kernel::scalar, 2}, 200000, t, false));
    }
    std::printf("\nSynchronisation: a sweep of one contact in each of two "
                "strips takes %.2f us on 1 thread and %.2f us on 2 (two "
                "claims, the end of the sweep and its close; no back-off to "
                "one thread): %.2f us per sweep of "
                "two threads, %.1f %% of "
                "a scalar sweep of the settled problem on 1 thread\n",
                1e6 * t1,
                1e6 * t2,
                1e6 * (t2 - t1),
                100. * (t2 - t1) * scalar_rate / problem.size());
  }
  std::printf("end: %s\n", machine_state().c_str());
  return 0;
}
