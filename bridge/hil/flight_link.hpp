// The simulator's end of the rig link: starts the flight-computer process (optionally
// under an emulator such as qemu-aarch64), talks the framed protocol of
// pinpoint/flight/link.hpp over pipes or a pseudo-terminal, and never blocks longer than
// the timeout it is given.
#pragma once
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pinpoint/flight/link.hpp"

namespace pinpoint {

enum class LinkMedium { kPipe, kPty };

struct FlightProcessSpec {
  std::vector<std::string> argv;  // runner words (e.g. qemu-aarch64 -L ...) + exe + args
  LinkMedium medium = LinkMedium::kPipe;
};

class FlightLink {
 public:
  explicit FlightLink(FlightProcessSpec spec);
  ~FlightLink();
  FlightLink(const FlightLink&) = delete;
  FlightLink& operator=(const FlightLink&) = delete;

  // (Re)starts the process; throws InputError when it cannot be started.
  void start();
  bool alive();
  // Kills the process (fault injection, or shutdown of a stuck one) and reaps it.
  void kill_process();
  // Sends a graceful shutdown, waits up to `timeout` for the exit, then kills.
  void stop(std::chrono::milliseconds timeout);

  // Writes raw bytes, waiting at most until `deadline` for room in the link (the pipe or
  // pseudo-terminal buffer fills when the flight computer stops reading); false when the
  // far end is gone or the deadline passed (then write_timed_out() is true).
  bool send_bytes(const uint8_t* data, size_t n, std::chrono::steady_clock::time_point deadline);
  bool send_bytes(const uint8_t* data, size_t n) { return send_bytes(data, n, default_deadline()); }
  // Encodes and sends one frame (the bytes are also returned in `bytes` when given).
  bool send_frame(const flight::link::Header& h, const uint8_t* payload, std::vector<uint8_t>* bytes = nullptr);
  bool send_frame(const flight::link::Header& h, const uint8_t* payload,
                  std::chrono::steady_clock::time_point deadline);
  // Whether the last failed send ran out of time (the computer stopped reading).
  bool write_timed_out() const { return write_timed_out_; }
  // The computer's side of the link ended (end of stream or an error on reading): it
  // exited or closed the link, whether or not its process has been reaped yet.
  bool closed() const { return closed_; }
  // How the last process ended ("exit status 127", "killed by signal 11 (Segmentation
  // fault)"), or "still running" / "not started".
  std::string exit_description();

  // Waits until a command frame arrives or the deadline passes. Frames of other types and
  // undecodable bytes are counted and skipped.
  std::optional<flight::link::CommandMsg> receive_command(std::chrono::steady_clock::time_point deadline);

  int restarts() const { return restarts_; }
  uint32_t rx_crc_errors() const { return decoder_.crc_errors; }

 private:
  FlightProcessSpec spec_;
  pid_t pid_ = -1;
  int to_fc_ = -1;
  int from_fc_ = -1;
  int pty_slave_ = -1;
  int restarts_ = -1;
  static std::chrono::steady_clock::time_point default_deadline() {
    return std::chrono::steady_clock::now() + std::chrono::seconds(2);
  }
  void note_exit(int status);
  bool write_timed_out_ = false;
  bool closed_ = false;
  std::string exit_;
  flight::link::Decoder decoder_{};
  std::vector<uint8_t> rx_;
  size_t rx_pos_ = 0;
  size_t rx_fill_ = 0;
};

// Splits a runner command line on spaces ("qemu-aarch64 -L /usr/aarch64-linux-gnu").
std::vector<std::string> split_words(const std::string& s);

}  // namespace pinpoint
