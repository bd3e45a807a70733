// Benchmark of the contact-dynamics solver (issue 4): rain about 4,200
// disks (diameters uniform in [4, 6] mm, e = 0.1, mu = 0.5) into a box
// 92 mean diameters wide (the largest series-B column, 2 R0 = 92 d), let
// them settle, then time steps of the settled packing with 1 and 2 threads:
// contacts, sweeps per step, contact updates per second in the NSGS loop,
// and ms per step split into detection (rough list + assembly), solve and
// update. A second measurement runs a fixed 200 sweeps per step on the
// settled packing, the raw speed of the NSGS loop.
//
//   benchmark_dem_nsgs [N_DISKS] [SETTLE_TIME_S] [MEASURED_STEPS] [PACKING]
//
// With PACKING (a file name), the settled packing is read from that
// checkpoint if it exists, and written to it otherwise, so that repeated
// measurements skip the settling. Times are wall-clock (the solver's
// timers); the CPU time of the process over each measurement is printed
// too, since on a shared machine the wall time of a thread that is not
// running counts against it.
//
// Built with the project (target benchmark_dem_nsgs), not run by ctest.

#include <slump/dem/nsgs_simd.h>
#include <slump/dem/rain_box.h>
#include <slump/dem/simulation.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace slump::dem;

namespace
{
  struct Figures
  {
    double contacts, sweeps, updates_per_s, detection_ms, solve_ms, update_ms;
    double cpu_ms, wall_ms;
    // Medians over the steps (robust to the preemptions of a shared
    // machine): detection, solve, update, whole step, ms; updates/s of the
    // median solve.
    double med_detection, med_solve, med_update, med_step, med_updates_per_s;
  };

  double median(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0. : v[v.size() / 2];
  }

  double cpu_seconds()
  {
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec
           + 1e-6 * u.ru_stime.tv_usec;
  }

  Figures measure(Simulation &sim, unsigned steps)
  {
    const RunStatistics before   = sim.statistics();
    double              contacts = 0.;
    const double        cpu0     = cpu_seconds();
    const auto          wall0    = std::chrono::steady_clock::now();
    std::vector<double> det, sol, upd, tot, rate;
    for (unsigned k = 0; k < steps; ++k)
    {
      const RunStatistics a = sim.statistics();
      sim.step();
      const RunStatistics &b = sim.statistics();
      contacts += sim.last_step().contacts;
      det.push_back(1e3 * (b.detection_time - a.detection_time));
      sol.push_back(1e3 * (b.solve_time - a.solve_time));
      upd.push_back(1e3 * (b.update_time - a.update_time));
      tot.push_back(det.back() + sol.back() + upd.back());
      rate.push_back(double(b.updates - a.updates)
                     / (b.solve_time - a.solve_time));
    }
    const double cpu = cpu_seconds() - cpu0;
    const double wall
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0)
          .count();
    const RunStatistics &after = sim.statistics();
    const double         n     = steps;
    const double         solve = after.solve_time - before.solve_time;
    return {contacts / n,
            double(after.sweeps - before.sweeps) / n,
            double(after.updates - before.updates) / solve,
            1e3 * (after.detection_time - before.detection_time) / n,
            1e3 * solve / n,
            1e3 * (after.update_time - before.update_time) / n,
            1e3 * cpu / n,
            1e3 * wall / n,
            median(det),
            median(sol),
            median(upd),
            median(tot),
            median(rate)};
  }

  void print(const char *label, const Figures &f)
  {
    std::printf("%s: contacts %.0f, sweeps/step %.2f\n"
                "    median step %.3f ms (detection %.3f, solve %.3f, update "
                "%.3f), NSGS %.3g updates/s\n"
                "    mean   step %.3f ms (detection %.3f, solve %.3f, update "
                "%.3f), NSGS %.3g updates/s; process CPU %.3f ms/step over "
                "%.3f ms wall\n",
                label,
                f.contacts,
                f.sweeps,
                f.med_step,
                f.med_detection,
                f.med_solve,
                f.med_update,
                f.med_updates_per_s,
                f.detection_ms + f.solve_ms + f.update_ms,
                f.detection_ms,
                f.solve_ms,
                f.update_ms,
                f.updates_per_s,
                f.cpu_ms,
                f.wall_ms);
  }
} // namespace

int
main(int argc, char **argv)
{
  const unsigned    n       = argc > 1 ? std::atoi(argv[1]) : 4200;
  const double      settle  = argc > 2 ? std::atof(argv[2]) : 1.5;
  const unsigned    steps   = argc > 3 ? std::atoi(argv[3]) : 1000;
  const std::string packing = argc > 4 ? argv[4] : "";

  RainBoxParameters box;
  box.n_disks = n;
  box.width   = 92 * 0.005;
  Rng                  placement(2024);
  SimulationParameters p;
  p.law.normal_law  = NormalLaw::restitution;
  p.law.restitution = 0.1;
  p.law.friction = p.law.wall_friction = 0.5;
  Simulation sim(make_rain_box(box, placement), p);

  const auto start = std::chrono::steady_clock::now();
  double     t_kin = 0.;
  bool       read  = false;
  if (!packing.empty())
  {
    FILE *f = std::fopen(packing.c_str(), "rb");
    if (f)
    {
      std::fclose(f);
      sim.read_checkpoint(packing);
      read = true;
      std::printf("settled packing read from %s (t = %.2f s)\n",
                  packing.c_str(),
                  sim.time());
    }
  }
  while (sim.time() < settle)
  {
    sim.step();
    if (sim.step_number() % 500 == 0)
      std::printf("settling: t = %.2f s, kinetic energy %.3g J/m, "
                  "contacts %u, sweeps %u\n",
                  sim.time(),
                  sim.system().disks.kinetic_energy(),
                  sim.last_step().contacts,
                  sim.last_step().sweeps);
  }
  t_kin
    = std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
  const RunStatistics &s = sim.statistics();
  std::printf("\n%u disks settled over %.2f s simulated (%lu steps) in %.1f s "
              "wall: %.1f sweeps/step, %.3g updates/s, %.2f ms/step, final "
              "kinetic energy %.3g J/m\n\n",
              n,
              sim.time(),
              (unsigned long)s.steps,
              t_kin,
              double(s.sweeps) / s.steps,
              s.updates / s.solve_time,
              1e3 * t_kin / s.steps,
              sim.system().disks.kinetic_energy());

  if (!packing.empty() && !read)
    sim.write_checkpoint(packing);

  std::printf("Settled packing, default solver (Quad %.4g, first check after "
              "%u sweeps, then every %u):\n",
              p.solver.tolerance,
              p.solver.first_check,
              p.solver.check_interval);
  for (unsigned threads : {1u, 2u})
  {
    sim.parameters().solver.threads = threads;
    measure(sim, 50); // warm-up
    const auto f = measure(sim, steps);
    print(threads == 1 ? "  1 thread" : "  2 threads", f);
  }
  std::printf("Settled packing, fixed 200 sweeps per step (raw NSGS loop):\n");
  sim.parameters().solver.tolerance  = 1e-300;
  sim.parameters().solver.max_sweeps = 200;
  for (unsigned threads : {1u, 2u})
  {
    sim.parameters().solver.threads = threads;
    measure(sim, 5);
    const auto f = measure(sim, 50);
    print(threads == 1 ? "  1 thread" : "  2 threads", f);
  }

  // The NSGS loop alone, on a copy of the last step's problem: the
  // minimum over 500 blocks of 10 sweeps is the speed of the loop when the
  // thread actually runs (the machine may be shared); one long solve of
  // 20,000 sweeps, with a Quad check every 2 sweeps and then every 10 (the
  // default after the first check), is the speed a run sees, check sweeps
  // and the machine's noise included.
  std::printf(
    "NSGS loop alone, settled problem, %zu contacts: minimum over "
    "500 blocks of 10 sweeps (the last a Quad check) | mean over "
    "one solve of 20,000 sweeps, check every 2 (every 10, the default):\n",
    sim.contacts().size());
  for (const bool simd : {false, true})
    for (const unsigned threads : {1u, 2u})
    {
      enable_simd(simd);
      ContactSet       c = sim.contacts();
      SlotVelocities   v = sim.slot_velocities();
      NsgsSolver       solver;
      SolverParameters one;
      one.max_sweeps     = 10;
      one.first_check    = 10;
      one.check_interval = 10;
      one.threads        = threads;
      one.tolerance      = 1e-300;
      Rng    rng(1);
      double best = 1e30;
      for (int k = 0; k < 500; ++k)
      {
        const auto t0 = std::chrono::steady_clock::now();
        solver.solve(c, v, one, rng);
        const double t
          = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count();
        best = std::min(best, t / 10.);
      }
      const double worker_share = 100. * double(solver.worker_blocks()) / 5000.;
      const auto   long_solve   = [&](const unsigned check_interval)
      {
        SolverParameters p = one;
        p.max_sweeps       = 20000;
        p.first_check      = 2;
        p.check_interval   = check_interval;
        const auto t0      = std::chrono::steady_clock::now();
        solver.solve(c, v, p, rng);
        return std::chrono::duration<double>(std::chrono::steady_clock::now()
                                             - t0)
                 .count()
               / p.max_sweeps;
      };
      const double mean = long_solve(2), mean_10 = long_solve(10);
      std::printf("  %-7s kernel, %u thread%s: %.1f us per sweep, %.3g "
                  "contact updates/s | %.1f us per sweep, %.3g updates/s "
                  "(every 10: %.1f us; second thread swept block 1 in "
                  "%.0f%% of the short blocks)\n",
                  simd ? "AVX-512" : "scalar",
                  threads,
                  threads > 1 ? "s" : " ",
                  1e6 * best,
                  c.size() / best,
                  1e6 * mean,
                  c.size() / mean,
                  1e6 * mean_10,
                  worker_share);
    }
  enable_simd(true);
  return 0;
}
