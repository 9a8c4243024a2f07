#pragma once
// FlightGear native controls packet, version 27 (FGNetCtrls in FlightGear's
// src/Network/net_ctrls.hxx, FG_NET_CTRLS_VERSION 27, FlightGear 2017 to
// 2020.3), as `fgfs --native-ctrls=socket,out,50,HOST,PORT,udp` sends it:
// the C++ struct's memory with every field in network byte order. The
// struct has hidden padding (4 bytes before each double that follows an odd
// number of u32s), so the offsets below are those of the struct as
// FlightGear's compilers lay it out (doubles 8-aligned), not a packed sum.
// A unit test checks them against a mirror struct's offsetof.
//
// Only what the cockpit uses is decoded: the primary flight controls, the
// first throttle (the collective of FlightGear's helicopter joystick
// configurations) and the freeze flags; the packet is refused unless its
// size and version match and those fields are finite and in range.

#include <cstddef>
#include <cstdint>
#include <span>

#include "ig/byte_io.hpp"

namespace pilcfd::cockpit::fg_ctrls {

inline constexpr std::uint32_t k_version = 27;
inline constexpr std::size_t k_size = 744;
inline constexpr std::uint32_t k_max_engines = 4;

namespace off {
inline constexpr std::size_t version = 0;  // u32, then 4 bytes of padding
inline constexpr std::size_t aileron = 8, elevator = 16, rudder = 24;  // f64 -1..1
inline constexpr std::size_t aileron_trim = 32, elevator_trim = 40, rudder_trim = 48;
inline constexpr std::size_t flaps = 56, spoilers = 64, speedbrake = 72;
inline constexpr std::size_t flaps_power = 80, flap_motor_ok = 84;
inline constexpr std::size_t num_engines = 88;  // u32
inline constexpr std::size_t master_bat = 92, master_alt = 108, magnetos = 124, starter_power = 140;  // u32[4]
inline constexpr std::size_t throttle = 160, mixture = 192, condition = 224;  // f64[4] (4 bytes padding at 156)
inline constexpr std::size_t fuel_pump_power = 256;                           // u32[4]
inline constexpr std::size_t prop_advance = 272;                              // f64[4]
inline constexpr std::size_t feed_tank_to = 304, reverse = 320;               // u32[4]
inline constexpr std::size_t engine_ok = 336, mag_left_ok = 352, mag_right_ok = 368;
inline constexpr std::size_t spark_plugs_ok = 384, oil_press_status = 400, fuel_pump_ok = 416;  // u32[4]
inline constexpr std::size_t num_tanks = 432, fuel_selector = 436;  // u32, u32[8]
inline constexpr std::size_t xfer_pump = 468, cross_feed = 488;     // u32[5], u32
inline constexpr std::size_t brake_left = 496, brake_right = 504;   // f64 (4 bytes padding at 492)
inline constexpr std::size_t copilot_brake_left = 512, copilot_brake_right = 520, brake_parking = 528;
inline constexpr std::size_t gear_handle = 536, master_avionics = 540;  // u32
inline constexpr std::size_t comm_1 = 544, comm_2 = 552, nav_1 = 560, nav_2 = 568;  // f64
inline constexpr std::size_t wind_speed_kt = 576, wind_dir_deg = 584, turbulence_norm = 592;
inline constexpr std::size_t temp_c = 600, press_inhg = 608, hground = 616, magvar = 624;  // f64
inline constexpr std::size_t icing = 632, speedup = 636, freeze = 640;  // u32
inline constexpr std::size_t reserved = 644;                            // u32[25]
}  // namespace off
static_assert(off::reserved + 25 * 4 == k_size);
static_assert(off::throttle % 8 == 0 && off::brake_left % 8 == 0 && off::prop_advance % 8 == 0);

// Bits of the freeze field.
inline constexpr std::uint32_t k_freeze_master = 0x01;

struct Decoded {
  double aileron;   // -1 (left) .. 1 (right)
  double elevator;  // -1 .. 1; FlightGear's sign: positive is stick forward (nose down)
  double rudder;    // -1 (left pedal) .. 1 (right pedal)
  double throttle;  // throttle[0], 0 .. 1
  std::uint32_t num_engines;
  std::uint32_t freeze;
};
DecodeResult<Decoded> decode(std::span<const std::uint8_t> datagram);

}  // namespace pilcfd::cockpit::fg_ctrls
