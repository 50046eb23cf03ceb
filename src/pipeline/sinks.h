// Where events go: one JSON object per line (JSON Lines).
//
//   stdout           standard output (flushed per event)
//   udp://HOST:PORT  one datagram per event over UDP (Boost.Asio, non-blocking: a datagram the
//                    kernel cannot take at once, or that a down receiver refuses, is dropped and
//                    counted; the caller never waits)
//   anything else    a file path (created or truncated; flushed per event)
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace pointing::pipeline {

struct SinkStats {
  std::int64_t written = 0;  ///< events handed over (to the stream, or to the kernel for UDP)
  std::int64_t dropped = 0;  ///< events not delivered (UDP: would block, receiver refused, ...)
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  /// Writes one event as one line; never throws for a delivery failure (counted instead) and
  /// never blocks on the network. Returns false when the event was dropped.
  virtual bool Write(const nlohmann::json& event) = 0;
  virtual const SinkStats& stats() const = 0;
  /// The destination as given ("stdout", "udp://...", or the file path).
  virtual std::string_view destination() const = 0;
};

/// @throws pointing::FileError if a file cannot be opened for writing;
/// std::invalid_argument for a malformed udp:// URI or a host that does not resolve.
std::unique_ptr<EventSink> OpenSink(std::string_view destination);

}  // namespace pointing::pipeline
