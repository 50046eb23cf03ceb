#include "pipeline/sinks.h"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/check.h"
#include "support/scratch_dir.h"

namespace pointing::pipeline {
namespace {

namespace ip = boost::asio::ip;

nlohmann::json MakeEvent(int n) { return {{"type", "phase"}, {"frame", n}, {"time_s", n * 0.1}}; }

// Receives up to `count` datagrams, waiting at most `timeout` overall.
std::vector<std::string> Receive(ip::udp::socket& socket, std::size_t count,
                                 std::chrono::milliseconds timeout) {
  std::vector<std::string> got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::array<char, 65536> buffer;
  while (got.size() < count && std::chrono::steady_clock::now() < deadline) {
    boost::system::error_code ec;
    const std::size_t n = socket.receive(boost::asio::buffer(buffer), 0, ec);
    if (ec == boost::asio::error::would_block) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    EXPECT_FALSE(ec) << ec.message();
    if (ec) break;
    got.emplace_back(buffer.data(), n);
  }
  return got;
}

TEST(UdpSink, DeliversEachEventAsOneDatagramOnLoopback) {
  boost::asio::io_context io;
  ip::udp::socket receiver(io, ip::udp::endpoint(ip::make_address("127.0.0.1"), 0));
  receiver.non_blocking(true);
  const int port = receiver.local_endpoint().port();
  auto sink = OpenSink("udp://127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(sink->destination(), "udp://127.0.0.1:" + std::to_string(port));
  for (int n = 0; n < 50; ++n) EXPECT_TRUE(sink->Write(MakeEvent(n)));
  const auto got = Receive(receiver, 50, std::chrono::seconds(5));
  ASSERT_EQ(got.size(), 50u);
  for (int n = 0; n < 50; ++n) {
    ASSERT_EQ(got[n].back(), '\n');
    EXPECT_EQ(nlohmann::json::parse(got[n]), MakeEvent(n));
  }
  EXPECT_EQ(sink->stats().written, 50);
  EXPECT_EQ(sink->stats().dropped, 0);
}

TEST(UdpSink, ReceiverDownDropsAndCountsWithoutBlocking) {
  // Bind and close a socket to get a port that nobody listens on.
  int port = 0;
  {
    boost::asio::io_context io;
    ip::udp::socket probe(io, ip::udp::endpoint(ip::make_address("127.0.0.1"), 0));
    port = probe.local_endpoint().port();
  }
  auto sink = OpenSink("udp://127.0.0.1:" + std::to_string(port));
  // The kernel reports the ICMP "port unreachable" of one datagram on a later send.
  for (int n = 0; n < 200; ++n) {
    sink->Write(MakeEvent(n));
    if (n % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(sink->stats().written + sink->stats().dropped, 200);
  EXPECT_GT(sink->stats().dropped, 0);
  // The receiver comes back: events flow again.
  boost::asio::io_context io;
  ip::udp::socket receiver(io, ip::udp::endpoint(ip::make_address("127.0.0.1"), port));
  receiver.non_blocking(true);
  int delivered = 0;
  for (int n = 0; n < 10; ++n) delivered += sink->Write(MakeEvent(1000 + n));
  EXPECT_GE(delivered, 9);  // at most one stale error is reported
  EXPECT_FALSE(Receive(receiver, 1, std::chrono::seconds(5)).empty());
}

TEST(OpenSink, MalformedUdpUrisThrow) {
  EXPECT_THROW(OpenSink("udp://127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(OpenSink("udp://127.0.0.1:0"), std::invalid_argument);
  EXPECT_THROW(OpenSink("udp://127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW(OpenSink("udp://:5000"), std::invalid_argument);
  EXPECT_THROW(OpenSink("udp://no-such-host.invalid:5000"), std::invalid_argument);
  EXPECT_THROW(OpenSink(""), std::invalid_argument);
}

TEST(FileSink, WritesJsonLines) {
  const testing::ScratchDir dir;
  const auto path = dir / "events.jsonl";
  {
    auto sink = OpenSink(path.string());
    for (int n = 0; n < 5; ++n) EXPECT_TRUE(sink->Write(MakeEvent(n)));
    EXPECT_EQ(sink->stats().written, 5);
  }
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) EXPECT_EQ(nlohmann::json::parse(line), MakeEvent(n++));
  EXPECT_EQ(n, 5);
}

TEST(FileSink, UnwritablePathIsAFileError) {
  try {
    OpenSink("/nonexistent-dir/events.jsonl");
    FAIL() << "no exception";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), "/nonexistent-dir/events.jsonl");
  }
}

}  // namespace
}  // namespace pointing::pipeline
