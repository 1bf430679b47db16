#include "bridge/hil/flight_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include "common/error.hpp"

namespace pinpoint {

namespace lk = flight::link;

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

FlightLink::FlightLink(FlightProcessSpec spec) : spec_(std::move(spec)) {
  lk::decoder_reset(decoder_);
  rx_.resize(8192);
}

FlightLink::~FlightLink() { stop(std::chrono::milliseconds(500)); }

namespace {
struct Pty {
  int master = -1, slave = -1;
  std::string slave_name;
};

// A pseudo-terminal in raw mode (no echo, no line discipline, no CR/LF translation). The
// harness keeps the slave side open too: without any open slave the master reads
// EIO/HUP, which would race with the start of the flight computer.
Pty open_raw_pty() {
  Pty p;
  p.master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (p.master < 0 || ::grantpt(p.master) != 0 || ::unlockpt(p.master) != 0) {
    throw InputError(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
  }
  p.slave_name = ::ptsname(p.master);
  p.slave = ::open(p.slave_name.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios t{};
  if (p.slave < 0 || ::tcgetattr(p.slave, &t) != 0)
    throw InputError("cannot configure the pseudo-terminal " + p.slave_name);
  ::cfmakeraw(&t);
  ::tcsetattr(p.slave, TCSANOW, &t);
  ::fcntl(p.master, F_SETFD, FD_CLOEXEC);
  return p;
}

// The child's side of fork(): its standard streams on the link (pipes) or on /dev/null
// (the pseudo-terminal is named on its command line), then the program.
[[noreturn]] void exec_flight_computer(LinkMedium medium, const int in_pipe[2], const int out_pipe[2], int master,
                                       std::vector<char*>& cargv) {
  if (medium == LinkMedium::kPipe) {
    ::dup2(in_pipe[0], 0);
    ::dup2(out_pipe[1], 1);
    ::close(in_pipe[0]);
    ::close(in_pipe[1]);
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
  } else {
    ::close(master);
    const int null_fd = ::open("/dev/null", O_RDWR);
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
  }
  ::execvp(cargv[0], cargv.data());
  _exit(127);
}
}  // namespace

void FlightLink::start() {
  // A write to a computer that died must fail with EPIPE (send_bytes returns false), not
  // end this process (pinpoint hil does the same; this covers every user of the link).
  ::signal(SIGPIPE, SIG_IGN);
  kill_process();
  if (spec_.argv.empty()) throw InputError("--flight-exe: no flight-computer program given");
  int in_pipe[2] = {-1, -1}, out_pipe[2] = {-1, -1};
  Pty pty;
  if (spec_.medium == LinkMedium::kPipe) {
    if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0)
      throw InputError(std::string("cannot create pipes: ") + std::strerror(errno));
  } else {
    pty = open_raw_pty();
    pty_slave_ = pty.slave;
  }
  std::vector<std::string> args = spec_.argv;
  if (spec_.medium == LinkMedium::kPty) {
    args.push_back("--device");
    args.push_back(pty.slave_name);
  }
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError(std::string("cannot fork the flight computer: ") + std::strerror(errno));
  if (pid == 0) exec_flight_computer(spec_.medium, in_pipe, out_pipe, pty.master, cargv);
  pid_ = pid;
  if (spec_.medium == LinkMedium::kPipe) {
    ::close(in_pipe[0]);
    ::close(out_pipe[1]);
    to_fc_ = in_pipe[1];
    from_fc_ = out_pipe[0];
  } else {
    to_fc_ = pty.master;
    from_fc_ = ::dup(pty.master);
  }
  ::fcntl(from_fc_, F_SETFL, ::fcntl(from_fc_, F_GETFL) | O_NONBLOCK);
  // Writes too: the deadline applies to them (send_bytes polls for room).
  ::fcntl(to_fc_, F_SETFL, ::fcntl(to_fc_, F_GETFL) | O_NONBLOCK);
  exit_.clear();
  closed_ = false;
  lk::decoder_reset(decoder_);
  ++restarts_;
}

bool FlightLink::alive() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    note_exit(status);
    pid_ = -1;
    return false;
  }
  if (r < 0 && errno == ECHILD) {
    // Reaped by someone else (SIGCHLD ignored by the parent of this process): gone.
    exit_ = "gone (exit status not available)";
    pid_ = -1;
    return false;
  }
  return true;
}

void FlightLink::note_exit(int status) {
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    exit_ = "exit status " + std::to_string(code) + (code == 127 ? " (the program could not be started)" : "");
  } else if (WIFSIGNALED(status)) {
    exit_ = "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
  }
}

std::string FlightLink::exit_description() {
  if (alive()) return "still running";
  return exit_.empty() ? "not started" : exit_;
}

void FlightLink::kill_process() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    exit_ = "killed by the rig";
    pid_ = -1;
  }
  if (to_fc_ >= 0) ::close(to_fc_);
  if (from_fc_ >= 0) ::close(from_fc_);
  if (pty_slave_ >= 0) ::close(pty_slave_);
  to_fc_ = from_fc_ = pty_slave_ = -1;
}

void FlightLink::stop(std::chrono::milliseconds timeout) {
  if (pid_ > 0 && to_fc_ >= 0) {
    const lk::Header h{lk::MsgType::kShutdown, 0, 0, 0, 0};
    send_frame(h, nullptr);
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until && alive())
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill_process();
}

bool FlightLink::send_bytes(const uint8_t* data, size_t n, std::chrono::steady_clock::time_point deadline) {
  write_timed_out_ = false;
  if (to_fc_ < 0) return false;
  while (n > 0) {
    const ssize_t w = ::write(to_fc_, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      // The link is full: the flight computer is not reading. Wait for room until the
      // deadline, never longer (a blocking write would hang the rig for good).
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        write_timed_out_ = true;
        return false;
      }
      const int wait_ms =
          static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count()) + 1;
      pollfd p{to_fc_, POLLOUT, 0};
      const int ready = ::poll(&p, 1, wait_ms);
      if (ready < 0 && errno != EINTR) return false;
      if (ready > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return false;
      continue;
    }
    if (w <= 0) return false;
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

bool FlightLink::send_frame(const lk::Header& h, const uint8_t* payload, std::vector<uint8_t>* bytes) {
  uint8_t buf[lk::kMaxFrameBytes];
  const size_t n = lk::encode_frame(h, payload, buf, sizeof buf);
  if (bytes) bytes->assign(buf, buf + n);
  return n > 0 && send_bytes(buf, n);
}

bool FlightLink::send_frame(const lk::Header& h, const uint8_t* payload,
                            std::chrono::steady_clock::time_point deadline) {
  uint8_t buf[lk::kMaxFrameBytes];
  const size_t n = lk::encode_frame(h, payload, buf, sizeof buf);
  return n > 0 && send_bytes(buf, n, deadline);
}

std::optional<lk::CommandMsg> FlightLink::receive_command(std::chrono::steady_clock::time_point deadline) {
  lk::CommandMsg msg{};
  for (;;) {
    // Decode what is buffered first.
    while (rx_pos_ < rx_.size() && rx_pos_ < rx_fill_) {
      lk::DecodeResult r = lk::decoder_push(decoder_, rx_[rx_pos_++]);
      for (int guard = 0; guard <= static_cast<int>(lk::kMaxFrameBytes) && r != lk::DecodeResult::kNeedMore; ++guard) {
        if (r == lk::DecodeResult::kFrame && decoder_.header.type == lk::MsgType::kCommand &&
            lk::decode_command(decoder_.payload, decoder_.header.length, &msg)) {
          return msg;
        }
        r = lk::decoder_drain(decoder_);
      }
    }
    rx_pos_ = rx_fill_ = 0;
    if (from_fc_ < 0) return std::nullopt;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    const int wait_ms =
        static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count()) + 1;
    pollfd p{from_fc_, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    const ssize_t n = ::read(from_fc_, rx_.data(), rx_.size());
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) {  // closed: the flight computer is gone
      closed_ = true;
      return std::nullopt;
    }
    rx_fill_ = static_cast<size_t>(n);
  }
}

}  // namespace pinpoint
