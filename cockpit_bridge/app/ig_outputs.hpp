#pragma once
// The image-generator side of pilcfd-cockpit: the flight model's states out
// to FlightGear (native FDM v24, and the rotor animation line) and X-Plane
// (VEHX) over UDP, each output on its own socket and timer at its own rate,
// and the log of every FlightGear frame sent (--ig-log).
//
// Each frame is rendered a fixed delay (20 ms by default) behind the clock,
// interpolated in the buffer of recent states (ig/state_buffer: slerp for
// the attitude, held, never extrapolated, when the stream stalls), then
// encoded by the pilcfd_cockpit library's encoders. The delay is what lets a
// 60 Hz frame fall between two 100 Hz states instead of repeating or
// skipping one. Runs on the node's io_context thread; states arrive there
// through push().

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <utility>  // before Asio: C++20 coroutine support in Boost 1.74 needs it
#include <boost/asio/io_context.hpp>

#include "ig/state_buffer.hpp"
#include "inceptor/mapping.hpp"
#include "node.hpp"
#include "pilcfd/net/asio_timer.hpp"
#include "pilcfd/net/udp.hpp"

namespace pilcfd::cockpit_app {

class ImageGeneratorOutputs {
 public:
  // The destinations of the mapping file (if any) and of the options; opens
  // every socket and the frame log. Throws config::ConfigError naming the
  // option or the file and key of a bad destination or an unwritable log.
  ImageGeneratorOutputs(const NodeOptions& options, const cockpit::Mapping* mapping, double render_delay_ms,
                        boost::asio::io_context& io, net::Clock& clock);
  ~ImageGeneratorOutputs();
  ImageGeneratorOutputs(const ImageGeneratorOutputs&) = delete;
  ImageGeneratorOutputs& operator=(const ImageGeneratorOutputs&) = delete;

  // A state from the flight model (its time_ns on this clock).
  void push(const cockpit::IgState& state) { m_states.push(state); }
  void start();
  void stop();

  double render_delay_ms() const { return m_render_delay_ms; }
  const cockpit::StateBuffer& states() const { return m_states; }
  std::uint64_t packets_sent() const;
  std::uint64_t send_errors() const;
  // "flightgear 127.0.0.1:5500 at 60 Hz, ..." ("none" without outputs).
  std::string description() const;
  // ", flightgear 127.0.0.1:5500 N packets" for each output.
  std::string packets_sent_by_output() const;

 private:
  struct Output {
    cockpit::IgKind kind;
    std::string label;  // "flightgear 127.0.0.1:5500"
    double rate_hz;
    std::unique_ptr<net::UdpSender> sender;
    std::unique_ptr<net::AsioPeriodicTimer> timer;
  };
  struct CloseFile {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  void on_tick(Output& out);

  boost::asio::io_context& m_io;
  net::Clock& m_clock;
  double m_render_delay_ms;
  std::vector<Output> m_outputs;
  std::unique_ptr<std::FILE, CloseFile> m_frame_log;  // --ig-log: every FlightGear frame sent
  cockpit::StateBuffer m_states;
};

}  // namespace pilcfd::cockpit_app
