#include "fdslam/session/signals.hpp"

#include <cassert>
#include <csignal>

namespace fdslam::session {
namespace {

volatile std::sig_atomic_t g_signal = 0;
bool g_active = false;
struct sigaction g_old_int {
}, g_old_term{};

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
}

}  // namespace

StopRequest::StopRequest() {
  assert(!g_active && "one StopRequest at a time");
  g_active = true;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the second Ctrl-C kills
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopRequest::~StopRequest() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_active = false;
}

bool StopRequest::requested() const {
  return g_signal != 0;
}

int StopRequest::signal() const {
  return static_cast<int>(g_signal);
}

}  // namespace fdslam::session
