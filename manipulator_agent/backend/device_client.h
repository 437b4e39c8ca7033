// The host side of docs/device_protocol.md over a ByteLink: the handshake (HELLO, version
// check, SET_WATCHDOG), numbered commands with ACK/NAK and retransmission, a keepalive so the
// device watchdog never fires while the host is alive, and the device's STATUS as the safety
// layer's DeviceReport.
//
// One command is in flight at a time; a newer one replaces it (a stale velocity is never sent
// after a fresh one). A command not acknowledged within ack_timeout_ms is sent again, at most
// max_retransmissions times; then (or when no frame, replaced or not, has been answered for
// ack_timeout_ms x (max_retransmissions + 1)), or when the link reports an error, or when the
// device answers with another protocol version, the link counts as lost (link_lost(), with the
// reason), and it stays lost: the process's safety layer latches the fault.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "manipulator_agent/backend/byte_link.h"
#include "manipulator_agent/protocol/frame_codec.h"
#include "manipulator_agent/protocol/messages.h"
#include "manipulator_agent/safety/safety_supervisor.h"

namespace gw::manipulator {

struct DeviceClientSettings {
  uint16_t device_watchdog_ms = 250;
  int64_t ack_timeout_ms = 20;
  int max_retransmissions = 3;
  int64_t keepalive_ms = 50;  // at most a third of the device watchdog
};

struct DeviceClientCounters {
  uint64_t sent = 0, retransmitted = 0, acked = 0, naked = 0, statuses = 0;
};

class DeviceClient {
 public:
  DeviceClient(ByteLink& link, const DeviceClientSettings& settings);

  // Sends HELLO; the handshake completes in Poll.
  void Start(int64_t now_ms);
  // Reads what the device sent (waiting up to wait_ms for the first byte), handles ACK/NAK,
  // retransmits, keeps the link alive.
  void Poll(int64_t now_ms, int wait_ms);
  // The safety layer's decision for this tick. Sent when it differs from the last one sent
  // and as the keepalive. A HOME, ESTOP or e-stop reset decided before the handshake is done
  // is kept and sent once the device is ready (the safety layer decides them only once).
  void Command(DeviceAction action, double translation_mm_s, double rotation_rad_s, int64_t now_ms);

  bool ready() const { return ready_; }
  bool link_lost() const { return !lost_.empty(); }
  const std::string& lost_reason() const { return lost_; }
  // The newest STATUS, as a report, and when it came.
  const std::optional<DeviceReport>& report() const { return report_; }
  int64_t report_ms() const { return report_ms_; }
  std::optional<protocol::HelloReplyPayload> hello() const { return hello_; }
  const DeviceClientCounters& counters() const { return counters_; }
  const protocol::DecoderCounters& decoder_counters() const { return decoder_.counters(); }

 private:
  void Transmit(protocol::Frame frame, int64_t now_ms);
  void Resend(int64_t now_ms);
  void Handle(const protocol::Frame& frame, int64_t now_ms);
  void Lose(const std::string& why);

  ByteLink& link_;
  DeviceClientSettings settings_;
  protocol::FrameDecoder decoder_;
  uint16_t next_seq_ = 0;
  // The frame in flight.
  std::optional<protocol::Frame> pending_;
  int64_t pending_sent_ms_ = 0;
  int pending_attempts_ = 0;
  int64_t unanswered_since_ms_ = 0;  // since the oldest frame still without an answer
  bool ready_ = false;
  std::string lost_;
  std::optional<protocol::HelloReplyPayload> hello_;
  std::optional<DeviceReport> report_;
  int64_t report_ms_ = 0;
  // The last command sent, for change detection and the keepalive.
  DeviceAction last_action_ = DeviceAction::kStop;
  double last_v_ = 0, last_w_ = 0;
  int64_t last_sent_ms_ = 0;
  bool sent_any_ = false;
  std::optional<DeviceAction> deferred_;
  DeviceClientCounters counters_;
};

}  // namespace gw::manipulator
