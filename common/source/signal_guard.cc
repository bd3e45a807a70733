#include <slump/common/signal_guard.h>

#include <csignal>

namespace slump
{
  namespace
  {
    volatile std::sig_atomic_t last_signal = 0;

    extern "C" void on_signal(const int s)
    {
      last_signal = s;
    }

    struct sigaction previous_int, previous_term, previous_usr1;
  } // namespace

  SignalGuard::SignalGuard()
  {
    last_signal             = 0;
    struct sigaction action = {};
    action.sa_handler       = on_signal;
    // As std::signal does on glibc: interrupted system calls restart.
    action.sa_flags = SA_RESTART;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int);
    sigaction(SIGTERM, &action, &previous_term);
    // mpirun (Open MPI) kills the ranks when it gets SIGTERM or SIGINT
    // itself (and exits 1), but forwards SIGUSR1 to them: `kill -USR1` of
    // mpirun interrupts an MPI run as SIGTERM interrupts a serial one.
    sigaction(SIGUSR1, &action, &previous_usr1);
  }

  SignalGuard::~SignalGuard()
  {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
    sigaction(SIGUSR1, &previous_usr1, nullptr);
  }

  int SignalGuard::received() const
  {
    return last_signal;
  }
} // namespace slump
