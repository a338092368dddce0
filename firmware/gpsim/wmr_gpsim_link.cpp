// wmr_link: a gpsim module that puts the simulated PIC's USART pins behind a pseudo-terminal.
//
// The module has three pins: `tx` (driven by the module, attach it to the PIC's RX pin RC7),
// `rx` (sampled, attach it to the PIC's TX pin RC6) and `en` (sampled, the firmware's
// drive-enable output, RD0). Bytes the bridge writes to the pty are sent to RC7 bit by bit; RC6
// is sampled in the middle of each bit after a start edge and complete bytes are written to the
// pty. All timing is gpsim cycle breakpoints; between slices of simulated time the module waits
// for the wall clock (poll on the pty and the control FIFO), so simulated time runs in real time.
//
// Configuration, read when the module is created (environment, so a launcher sets it per run):
//   WMR_GPSIM_LINK            path of the symlink to the pty's slave (required)
//   WMR_GPSIM_CONTROL         control FIFO (made afresh): lines "stats", "quit"
//   WMR_GPSIM_STATS           JSON statistics file, written on "stats", "quit" and SIGTERM
//   WMR_GPSIM_CYCLES_PER_BIT  bit time in instruction cycles (default the firmware's: 4 (SPBRG +
//   1),
//                             20 for SPBRG 4 = 250 000 baud at 20 MHz with BRGH 1)
//   WMR_GPSIM_PACING          realtime (default) or free
//   WMR_GPSIM_SLICE_CYCLES    simulated cycles between wall-clock checks (2500 = 0.5 ms)
//   WMR_GPSIM_LEAD_US         how far simulated time may run ahead of the wall clock during an
//                             exchange (10000 = one control period; 0: never beyond a slice)
//
// Lead: from bytes for the PIC until its answer is out (or kAnswerWindow cycles after the last
// byte to the PIC, for a frame it does not answer) the module does not wait at the slice
// boundaries, up to WMR_GPSIM_LEAD_US ahead of the wall clock: the exchange is simulated in one
// go, not in ten waits each of which a loaded host may stretch. What the PIC sends is held
// until the wall time it left the PIC (ReleaseQueue), so the host never gets a byte earlier
// than from the real chip; bytes from the host during a lead enter the PIC late by the lead.
#define IN_MODULE

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

// gpsim 0.31's headers are not warning-clean under -Wpedantic.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <gpsim/gpsim_time.h>
#include <gpsim/modules.h>
#include <gpsim/stimuli.h>
#include <gpsim/trigger.h>
#pragma GCC diagnostic pop

#include "pty.hpp"
#include "uart_line.hpp"

#ifndef WMR_FIRMWARE_CYCLES_PER_BIT
#error "WMR_FIRMWARE_CYCLES_PER_BIT (4 (SPBRG + 1), the firmware's bit time) comes from the build"
#endif
#define WMR_STR2(x) #x
#define WMR_STR(x) WMR_STR2(x)

namespace {

// The firmware's bit time (firmware/CMakeLists.txt: WMR_FIRMWARE_SPBRG).
constexpr const char* kDefaultCyclesPerBit = WMR_STR(WMR_FIRMWARE_CYCLES_PER_BIT);

using wmr::firmware::ReleaseQueue;
using wmr::firmware::UartReceiver;
using wmr::firmware::UartTransmitter;
using wmr::firmware::WallPacer;

volatile std::sig_atomic_t g_terminate = 0;
// The pacer handles the flag within a slice; alarm(1) ends a process whose simulation is not
// running (a script error stopped it) the default way.
void OnTerminate(int) {
  g_terminate = 1;
  alarm(1);
}

std::string Env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : std::string(fallback);
}

[[noreturn]] void Fatal(const std::string& what) {
  std::fprintf(stderr, "wmr_link: %s\n", what.c_str());
  std::fflush(stderr);
  std::_Exit(2);
}

std::int64_t MonotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

class LinkModule;

// One cycle breakpoint owner: gpsim calls back the module through it.
class Alarm : public TriggerObject {
 public:
  enum class Kind { kDrive, kSample, kPace };
  Alarm(LinkModule* m, Kind k) : module_(m), kind_(k) {}
  void callback() override;
  void Arm(std::uint64_t cycle) {
    armed_ = true;
    get_cycles().set_break(cycle, this);
  }
  bool armed_ = false;

 private:
  LinkModule* module_;
  Kind kind_;
};

// The sampled pins: each level change is reported to the module.
class SensePin : public IOPIN {
 public:
  SensePin(LinkModule* m, const char* name, bool initial) : IOPIN(name), module_(m) {
    bDrivenState = initial;
  }
  void setDrivenState(bool state) override;

 private:
  LinkModule* module_;
};

class LinkModule : public Module {
 public:
  explicit LinkModule(const char* name);
  ~LinkModule() override = default;

  static Module* Construct(const char* name) { return new LinkModule(name); }

  void OnDrive();
  void OnSample();
  void OnPace();
  void OnLevel(SensePin* pin, bool level);

 private:
  void Serve(std::int64_t wait_ns);
  void ReadPty();
  void ReadControl();
  bool InExchange();
  void ReleaseDue();
  double SimSeconds() {
    return static_cast<double>(Now() - start_cycle_) * get_cycles().seconds_per_cycle();
  }
  void StartDriving();
  void WriteStats();
  [[noreturn]] void Quit(int code);
  std::uint64_t Now() { return get_cycles().get(); }

  std::uint32_t cycles_per_bit_;
  std::uint64_t slice_cycles_;
  std::int64_t lead_ns_;
  bool realtime_;
  std::string link_path_, control_path_, stats_path_;
  std::unique_ptr<wmr::serial::Pty> pty_;
  int control_fd_ = -1;
  std::string control_line_;

  IO_bi_directional* tx_pin_;
  SensePin* rx_pin_;
  SensePin* en_pin_;
  Alarm drive_{this, Alarm::Kind::kDrive};
  Alarm sample_{this, Alarm::Kind::kSample};
  Alarm pace_{this, Alarm::Kind::kPace};
  UartTransmitter to_pic_;
  UartReceiver from_pic_;
  WallPacer pacer_{100'000'000};  // 100 ms behind: resynchronise instead of running free
  ReleaseQueue release_;          // bytes from the PIC not yet due on the wall clock
  // The exchange (InExchange): the last byte to the PIC, the last line activity from it.
  std::uint64_t last_to_pic_ = 0, last_from_pic_ = 0;
  bool exchanged_ = false;

  bool started_ = false;
  std::uint64_t start_cycle_ = 0;
  std::int64_t start_wall_ns_ = 0;
  double start_cpu_s_ = 0;

  // Statistics.
  std::uint64_t bytes_to_pic_ = 0, bytes_from_pic_ = 0, framing_errors_ = 0, glitches_ = 0;
  std::uint64_t pty_write_drops_ = 0, en_rises_ = 0, en_falls_ = 0, held_max_ = 0;
  bool en_level_ = false;
  // Turnaround: the end of the stop bit of a delimiter (0x00) that emptied the queue to the
  // PIC, to the next start bit from the PIC: the firmware's decode + law + encode time.
  std::optional<std::uint64_t> delimiter_end_;
  std::vector<std::uint32_t> turnaround_;
};

void Alarm::callback() {
  armed_ = false;
  switch (kind_) {
    case Kind::kDrive:
      module_->OnDrive();
      break;
    case Kind::kSample:
      module_->OnSample();
      break;
    case Kind::kPace:
      module_->OnPace();
      break;
  }
}

void SensePin::setDrivenState(bool state) {
  const bool changed = state != bDrivenState;
  IOPIN::setDrivenState(state);
  if (changed) module_->OnLevel(this, state);
}

LinkModule::LinkModule(const char* name)
    : Module(name, "wmr-hil: the PIC's USART pins behind a pseudo-terminal"),
      cycles_per_bit_(static_cast<std::uint32_t>(std::strtoul(
          Env("WMR_GPSIM_CYCLES_PER_BIT", kDefaultCyclesPerBit).c_str(), nullptr, 10))),
      slice_cycles_(std::strtoull(Env("WMR_GPSIM_SLICE_CYCLES", "2500").c_str(), nullptr, 10)),
      lead_ns_(1000 * std::strtoll(Env("WMR_GPSIM_LEAD_US", "10000").c_str(), nullptr, 10)),
      realtime_(Env("WMR_GPSIM_PACING", "realtime") != "free"),
      link_path_(Env("WMR_GPSIM_LINK", "")),
      control_path_(Env("WMR_GPSIM_CONTROL", "")),
      stats_path_(Env("WMR_GPSIM_STATS", "")),
      to_pic_(cycles_per_bit_ >= 4 ? cycles_per_bit_ : WMR_FIRMWARE_CYCLES_PER_BIT),
      from_pic_(cycles_per_bit_ >= 4 ? cycles_per_bit_ : WMR_FIRMWARE_CYCLES_PER_BIT) {
  if (cycles_per_bit_ < 4) Fatal("WMR_GPSIM_CYCLES_PER_BIT must be at least 4");
  if (slice_cycles_ < 100) Fatal("WMR_GPSIM_SLICE_CYCLES must be at least 100");
  if (lead_ns_ < 0 || lead_ns_ > 100'000'000) {
    Fatal("WMR_GPSIM_LEAD_US must be 0..100000 (microseconds)");
  }
  if (Env("WMR_GPSIM_PACING", "realtime") != "free" &&
      Env("WMR_GPSIM_PACING", "realtime") != "realtime") {
    Fatal("WMR_GPSIM_PACING must be realtime or free");
  }
  if (link_path_.empty()) Fatal("WMR_GPSIM_LINK is not set (the path of the pty's symlink)");

  create_pkg(3);
  tx_pin_ = new IO_bi_directional("tx");
  tx_pin_->update_direction(IOPIN::DIR_OUTPUT, true);
  tx_pin_->putState(true);  // the line idles high
  rx_pin_ = new SensePin(this, "rx", true);
  en_pin_ = new SensePin(this, "en", false);
  addSymbol(tx_pin_);
  addSymbol(rx_pin_);
  addSymbol(en_pin_);
  assign_pin(1, tx_pin_);
  assign_pin(2, rx_pin_);
  assign_pin(3, en_pin_);

  if (!control_path_.empty()) {
    // A fresh FIFO: lines a writer left in an old one are not this run's commands.
    unlink(control_path_.c_str());
    if (mkfifo(control_path_.c_str(), 0600) != 0) {
      Fatal("mkfifo " + control_path_ + ": " + std::strerror(errno));
    }
    // O_RDWR: the FIFO never reads EOF when a writer goes away.
    control_fd_ = open(control_path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (control_fd_ < 0) Fatal("open " + control_path_ + ": " + std::strerror(errno));
  }
  try {
    pty_ = std::make_unique<wmr::serial::Pty>(link_path_);
  } catch (const std::exception& e) {
    Fatal(std::string("pty: ") + e.what());
  }
  std::signal(SIGTERM, OnTerminate);
  std::signal(SIGINT, OnTerminate);
  std::printf("wmr_link: pty %s at %s, %u cycles per bit, %s\n", pty_->slave_path().c_str(),
              link_path_.c_str(), cycles_per_bit_, realtime_ ? "real time" : "free running");
  std::fflush(stdout);
  pace_.Arm(Now() + 1);
}

void LinkModule::OnLevel(SensePin* pin, bool level) {
  if (pin == en_pin_) {
    (level ? en_rises_ : en_falls_)++;
    en_level_ = level;
    return;
  }
  if (level) return;
  if (const auto first = from_pic_.OnFallingEdge(Now())) {
    if (delimiter_end_) {
      turnaround_.push_back(static_cast<std::uint32_t>(Now() - *delimiter_end_));
      delimiter_end_.reset();
    }
    sample_.Arm(*first);
  }
}

void LinkModule::OnSample() {
  const auto s = from_pic_.OnSample(Now(), rx_pin_->getDrivenState());
  last_from_pic_ = Now();
  if (s.byte) {
    ++bytes_from_pic_;
    const std::uint8_t b = *s.byte;
    if (realtime_) {
      release_.Hold(b, pacer_.WallOf(static_cast<std::int64_t>(SimSeconds() * 1e9)));
      held_max_ = std::max<std::uint64_t>(held_max_, release_.size());
    } else if (write(pty_->master_fd(), &b, 1) != 1) {
      ++pty_write_drops_;
    }
  }
  if (s.framing_error) ++framing_errors_;
  if (s.glitch) ++glitches_;
  if (s.next) sample_.Arm(*s.next);
}

void LinkModule::StartDriving() {
  if (!drive_.armed_ && !to_pic_.busy() && to_pic_.queued() > 0) OnDrive();
}

void LinkModule::OnDrive() {
  const auto s = to_pic_.Advance(Now());
  tx_pin_->putState(s.level);
  if (s.finished) {
    ++bytes_to_pic_;
    last_to_pic_ = Now();
    exchanged_ = true;
    if (*s.finished == 0 && to_pic_.queued() == 0 && !s.next) delimiter_end_ = Now();
  }
  if (s.next) drive_.Arm(*s.next);
}

void LinkModule::OnPace() {
  if (!started_) {
    started_ = true;
    start_cycle_ = Now();
    start_wall_ns_ = MonotonicNs();
    start_cpu_s_ = CpuSeconds();
  }
  std::int64_t wait_ns = 0;
  if (realtime_) {
    ReleaseDue();
    wait_ns = pacer_.WaitNs(static_cast<std::int64_t>(SimSeconds() * 1e9),
                            MonotonicNs() - start_wall_ns_, InExchange() ? lead_ns_ : 0);
  }
  Serve(wait_ns);
  if (g_terminate) Quit(0);
  pace_.Arm(Now() + slice_cycles_);
}

// An exchange is under way: bytes for the PIC queued or on the line, its answer awaited (up to
// kAnswerWindow cycles after the last byte to it: the law takes under 20 000), or the PIC
// sending (until two byte times after its last line activity: the gaps between its bytes).
bool LinkModule::InExchange() {
  constexpr std::uint64_t kAnswerWindow = 25'000;  // 5 ms at 20 MHz
  if (to_pic_.busy() || to_pic_.queued() > 0 || from_pic_.busy()) return true;
  if (!exchanged_) return false;
  if (delimiter_end_ && Now() - last_to_pic_ < kAnswerWindow) return true;
  return Now() - last_from_pic_ < 20ULL * cycles_per_bit_;
}

// Writes the held bytes whose wall time has come (in one write).
void LinkModule::ReleaseDue() {
  if (release_.empty()) return;
  const std::deque<std::uint8_t> due = release_.TakeDue(MonotonicNs() - start_wall_ns_);
  if (due.empty()) return;
  const std::vector<std::uint8_t> buf(due.begin(), due.end());
  const ssize_t n = write(pty_->master_fd(), buf.data(), buf.size());
  if (n < static_cast<ssize_t>(buf.size())) {
    pty_write_drops_ += buf.size() - static_cast<std::size_t>(std::max<ssize_t>(n, 0));
  }
}

// Waits up to wait_ns for the pty and the control FIFO, handling what arrives (at least one
// non-blocking look at both), and releases held bytes: it wakes for the last one held.
void LinkModule::Serve(std::int64_t wait_ns) {
  const std::int64_t deadline = MonotonicNs() + wait_ns;
  for (;;) {
    pollfd fds[2] = {{pty_->master_fd(), POLLIN, 0}, {control_fd_, POLLIN, 0}};
    std::int64_t until = deadline;
    if (!release_.empty()) until = std::min(until, release_.last_due_ns() + start_wall_ns_);
    const std::int64_t left = std::max<std::int64_t>(0, until - MonotonicNs());
    const timespec ts{static_cast<time_t>(left / 1'000'000'000),
                      static_cast<long>(left % 1'000'000'000)};
    const int n = ppoll(fds, control_fd_ >= 0 ? 2 : 1, &ts, nullptr);
    if (n > 0 && (fds[0].revents & POLLIN)) ReadPty();
    if (n > 0 && control_fd_ >= 0 && (fds[1].revents & POLLIN)) ReadControl();
    if (realtime_) ReleaseDue();
    if (g_terminate || MonotonicNs() >= deadline) return;
    if (n > 0 && (fds[0].revents & POLLIN)) return;  // bytes for the PIC: simulate on now
  }
}

void LinkModule::ReadPty() {
  std::uint8_t buf[256];
  const ssize_t n = read(pty_->master_fd(), buf, sizeof buf);
  for (ssize_t i = 0; i < n; ++i) to_pic_.Queue(buf[i]);
  StartDriving();
}

void LinkModule::ReadControl() {
  char buf[128];
  const ssize_t n = read(control_fd_, buf, sizeof buf);
  for (ssize_t i = 0; i < n; ++i) {
    if (buf[i] != '\n') {
      control_line_ += buf[i];
      continue;
    }
    if (control_line_ == "stats") {
      WriteStats();
    } else if (control_line_ == "quit") {
      Quit(0);
    } else {
      std::fprintf(stderr, "wmr_link: unknown control command '%s' (stats, quit)\n",
                   control_line_.c_str());
    }
    control_line_.clear();
  }
}

void LinkModule::WriteStats() {
  const double sim_s = static_cast<double>(Now() - start_cycle_) * get_cycles().seconds_per_cycle();
  const double wall_s = static_cast<double>(MonotonicNs() - start_wall_ns_) * 1e-9;
  const double cpu_s = CpuSeconds() - start_cpu_s_;
  std::vector<std::uint32_t> t = turnaround_;
  std::sort(t.begin(), t.end());
  auto at = [&t](double q) {
    return t.empty() ? 0u : t[static_cast<std::size_t>(q * static_cast<double>(t.size() - 1))];
  };
  char text[1400];
  std::snprintf(
      text, sizeof text,
      "{\"sim_s\": %.6f, \"wall_s\": %.6f, \"cpu_s\": %.6f, \"cycles\": %llu, "
      "\"realtime\": %s, \"resyncs\": %llu, \"max_lag_ms\": %.3f, \"lead_us\": %lld, "
      "\"max_lead_ms\": %.3f, \"held_max\": %llu, "
      "\"bytes_to_pic\": %llu, \"bytes_from_pic\": %llu, \"framing_errors\": %llu, "
      "\"glitches\": %llu, \"pty_write_drops\": %llu, \"en_level\": %d, "
      "\"en_rises\": %llu, \"en_falls\": %llu, \"turnaround_count\": %zu, "
      "\"turnaround_cycles_min\": %u, \"turnaround_cycles_p50\": %u, "
      "\"turnaround_cycles_p99\": %u, \"turnaround_cycles_max\": %u}\n",
      sim_s, wall_s, cpu_s, static_cast<unsigned long long>(Now() - start_cycle_),
      realtime_ ? "true" : "false", static_cast<unsigned long long>(pacer_.resyncs()),
      static_cast<double>(pacer_.max_lag_ns()) * 1e-6, static_cast<long long>(lead_ns_ / 1000),
      static_cast<double>(pacer_.max_lead_ns()) * 1e-6, static_cast<unsigned long long>(held_max_),
      static_cast<unsigned long long>(bytes_to_pic_),
      static_cast<unsigned long long>(bytes_from_pic_),
      static_cast<unsigned long long>(framing_errors_), static_cast<unsigned long long>(glitches_),
      static_cast<unsigned long long>(pty_write_drops_), en_level_ ? 1 : 0,
      static_cast<unsigned long long>(en_rises_), static_cast<unsigned long long>(en_falls_),
      t.size(), at(0.0), at(0.5), at(0.99), t.empty() ? 0u : t.back());
  if (stats_path_.empty()) {
    std::fputs(text, stdout);
    std::fflush(stdout);
    return;
  }
  const std::string tmp = stats_path_ + ".tmp";
  if (FILE* f = std::fopen(tmp.c_str(), "w")) {
    std::fputs(text, f);
    std::fclose(f);
    std::rename(tmp.c_str(), stats_path_.c_str());
  }
}

void LinkModule::Quit(int code) {
  // Bytes still held go out now (a quit does not wait for the wall clock).
  while (!release_.empty()) {
    const std::deque<std::uint8_t> rest = release_.TakeDue(release_.last_due_ns());
    const std::vector<std::uint8_t> buf(rest.begin(), rest.end());
    if (write(pty_->master_fd(), buf.data(), buf.size()) != static_cast<ssize_t>(buf.size())) {
      ++pty_write_drops_;
    }
  }
  WriteStats();
  pty_.reset();  // removes the symlink
  if (control_fd_ >= 0) {
    close(control_fd_);
    unlink(control_path_.c_str());
  }
  std::printf("wmr_link: quit after %.3f s simulated\n",
              static_cast<double>(Now() - start_cycle_) * get_cycles().seconds_per_cycle());
  std::fflush(stdout);
  std::_Exit(code);
}

Module_Types available_modules[] = {
    {{"wmr_link", "wmr_link"}, LinkModule::Construct},
    {{nullptr, nullptr}, nullptr},
};

}  // namespace

extern "C" {
// The entry point gpsim looks up in a module library.
Module_Types* get_mod_list() { return available_modules; }
}
