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

    struct sigaction previous_int, previous_term;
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
  }

  SignalGuard::~SignalGuard()
  {
    sigaction(SIGINT, &previous_int, nullptr);
    sigaction(SIGTERM, &previous_term, nullptr);
  }

  int SignalGuard::received() const
  {
    return last_signal;
  }
} // namespace slump
