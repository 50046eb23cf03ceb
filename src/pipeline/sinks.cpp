#include "pipeline/sinks.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <charconv>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "common/check.h"

namespace pointing::pipeline {

namespace {

class StreamSink final : public EventSink {
 public:
  StreamSink(std::ostream& out, std::string destination)
      : out_(out), destination_(std::move(destination)) {}
  bool Write(const nlohmann::json& event) override {
    out_ << event.dump() << '\n';
    out_.flush();
    if (!out_) {
      ++stats_.dropped;
      out_.clear();
      return false;
    }
    ++stats_.written;
    return true;
  }
  const SinkStats& stats() const override { return stats_; }
  std::string_view destination() const override { return destination_; }

 private:
  std::ostream& out_;
  std::string destination_;
  SinkStats stats_;
};

class FileSink final : public EventSink {
 public:
  explicit FileSink(std::string path) : path_(std::move(path)), file_(path_, std::ios::trunc) {
    if (!file_) throw FileError(path_, "", "cannot open the events file for writing");
    sink_ = std::make_unique<StreamSink>(file_, path_);
  }
  bool Write(const nlohmann::json& event) override { return sink_->Write(event); }
  const SinkStats& stats() const override { return sink_->stats(); }
  std::string_view destination() const override { return path_; }

 private:
  std::string path_;
  std::ofstream file_;
  std::unique_ptr<StreamSink> sink_;
};

class UdpSink final : public EventSink {
 public:
  UdpSink(std::string destination, const std::string& host, const std::string& port)
      : destination_(std::move(destination)), socket_(io_) {
    namespace ip = boost::asio::ip;
    boost::system::error_code ec;
    ip::udp::resolver resolver(io_);
    const auto endpoints = resolver.resolve(host, port, ec);
    if (ec || endpoints.empty()) {
      throw std::invalid_argument("events sink " + destination_ + ": cannot resolve host '" + host +
                                  "': " + ec.message());
    }
    const ip::udp::endpoint endpoint = *endpoints.begin();
    socket_.open(endpoint.protocol());
    socket_.non_blocking(true);
    // Connected, so that a receiver that is down (ICMP port unreachable) is reported as an error
    // on later sends and those events are counted as dropped.
    socket_.connect(endpoint, ec);
    if (ec) {
      throw std::invalid_argument("events sink " + destination_ +
                                  ": cannot connect: " + ec.message());
    }
  }
  bool Write(const nlohmann::json& event) override {
    const std::string line = event.dump() + '\n';
    boost::system::error_code ec;
    socket_.send(boost::asio::buffer(line), 0, ec);
    if (ec) {
      ++stats_.dropped;
      return false;
    }
    ++stats_.written;
    return true;
  }
  const SinkStats& stats() const override { return stats_; }
  std::string_view destination() const override { return destination_; }

 private:
  std::string destination_;
  boost::asio::io_context io_;
  boost::asio::ip::udp::socket socket_;
  SinkStats stats_;
};

}  // namespace

std::unique_ptr<EventSink> OpenSink(std::string_view destination) {
  if (destination == "stdout" || destination == "-") {
    return std::make_unique<StreamSink>(std::cout, "stdout");
  }
  constexpr std::string_view kUdp = "udp://";
  if (destination.starts_with(kUdp)) {
    std::string_view rest = destination.substr(kUdp.size());
    const auto colon = rest.rfind(':');
    std::string_view host = colon == std::string_view::npos ? "" : rest.substr(0, colon);
    const std::string_view port = colon == std::string_view::npos ? "" : rest.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
      host = host.substr(1, host.size() - 2);  // [::1]
    }
    int port_number = 0;
    const auto [end, err] = std::from_chars(port.data(), port.data() + port.size(), port_number);
    if (host.empty() || port.empty() || err != std::errc() || end != port.data() + port.size() ||
        port_number < 1 || port_number > 65535) {
      throw std::invalid_argument("events sink '" + std::string(destination) +
                                  "': expected udp://HOST:PORT with PORT in 1..65535");
    }
    return std::make_unique<UdpSink>(std::string(destination), std::string(host),
                                     std::string(port));
  }
  POINTING_CHECK(!destination.empty(), "events sink: empty destination");
  return std::make_unique<FileSink>(std::string(destination));
}

}  // namespace pointing::pipeline
