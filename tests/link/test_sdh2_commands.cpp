// SPDX-License-Identifier: Apache-2.0
// The SDH2's command codes, names and return codes, against the numbers in Schunk's headers.
#include "sdh/link/sdh2_commands.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

using namespace sdh::sdh2;

TEST_CASE("binary command codes are the firmware's", "[sdh2][commands]") {
  // sdh_command_codes.h counts up from CMDC_V = 128 in this order.
  CHECK(static_cast<int>(Command::v) == 128);
  CHECK(static_cast<int>(Command::vel) == 129);
  CHECK(static_cast<int>(Command::rvel) == 130);
  CHECK(static_cast<int>(Command::pos) == 131);
  CHECK(static_cast<int>(Command::state) == 132);
  CHECK(static_cast<int>(Command::p) == 133);
  CHECK(static_cast<int>(Command::a) == 134);
  CHECK(static_cast<int>(Command::m) == 135);
  CHECK(static_cast<int>(Command::stop) == 136);
  CHECK(static_cast<int>(Command::vp) == 137);
  CHECK(static_cast<int>(Command::con) == 138);
  CHECK(static_cast<int>(Command::tpap) == 139);
  CHECK(static_cast<int>(Command::tvav) == 140);
  CHECK(static_cast<int>(Command::vlim) == 141);
  CHECK(static_cast<int>(Command::alim) == 142);
  CHECK(static_cast<int>(Command::temp) == 145);
  CHECK(static_cast<int>(Command::ver) == 148);
  CHECK(static_cast<int>(Command::numaxis) == 152);
  CHECK(static_cast<int>(Command::p_min) == 153);
  CHECK(static_cast<int>(Command::p_max) == 154);
  CHECK(static_cast<int>(Command::igrip) == 157);
  CHECK(static_cast<int>(Command::ihold) == 158);
  CHECK(static_cast<int>(Command::ilim) == 163);
  CHECK(static_cast<int>(Command::power) == 164);
  CHECK(static_cast<int>(Command::change_channel) == 171);
}

TEST_CASE("every code from 128 to 171 is a command with a name that maps back to it", "[sdh2][commands]") {
  for (int code = 0; code < 256; ++code) {
    const auto byte = static_cast<std::uint8_t>(code);
    INFO(code);
    REQUIRE(is_command_code(byte) == (code >= 128 && code <= 171));
    if (!is_command_code(byte)) continue;
    const auto command = static_cast<Command>(byte);
    const std::string name = to_string(command);
    REQUIRE(name != "unknown");
    REQUIRE(command_from_name(name) == command);
  }
}

TEST_CASE("names are the library's lower-case ASCII commands, matched in any case", "[sdh2][commands]") {
  CHECK(std::string(to_string(Command::p_min)) == "p_min");
  CHECK(std::string(to_string(Command::ver_date)) == "ver_date");
  CHECK(std::string(to_string(Command::get_duration)) == "get_duration");
  CHECK(std::string(to_string(Command::power)) == "power");
  CHECK(command_from_name("VLIM") == Command::vlim);
  CHECK(command_from_name("Vlim") == Command::vlim);
  CHECK(command_from_name("P_MAX") == Command::p_max);
  CHECK(command_from_name("temp") == Command::temp);
  CHECK_FALSE(command_from_name("vlimx").has_value());
  CHECK_FALSE(command_from_name("").has_value());
  CHECK_FALSE(command_from_name("p min").has_value());
}

TEST_CASE("return codes are the firmware's E numbers", "[sdh2][commands]") {
  // The reference's examples: E13 unknown command, E24 range error, E28 axis disabled,
  // E29 over temperature.
  CHECK(static_cast<int>(ReturnCode::cmd_unknown) == 13);
  CHECK(static_cast<int>(ReturnCode::range_error) == 24);
  CHECK(static_cast<int>(ReturnCode::axis_disabled) == 28);
  CHECK(static_cast<int>(ReturnCode::over_temperature) == 29);
  CHECK(static_cast<int>(ReturnCode::unknown_error) == 36);
  CHECK(std::string(to_string(ReturnCode::ok)) == "ok");
  CHECK(std::string(to_string(ReturnCode::range_error)) == "range_error");
  CHECK(std::string(to_string(ReturnCode::over_temperature)) == "over_temperature");
  CHECK(std::string(to_string(ReturnCode::unknown_error)) == "unknown_error");
  CHECK(std::string(to_string(static_cast<ReturnCode>(37))) == "unknown");
  CHECK(is_return_code(36));
  CHECK_FALSE(is_return_code(37));
}

TEST_CASE("axis states and the binary and text commands", "[sdh2][commands]") {
  CHECK(std::string(to_string(AxisState::idle)) == "idle");
  CHECK(std::string(to_string(AxisState::disabled)) == "disabled");
  CHECK(static_cast<int>(AxisState::limits_reached) == 7);
  CHECK(std::string(to_string(static_cast<AxisState>(8))) == "unknown");
  CHECK(static_cast<int>(Controller::velocity_acceleration) == 2);
  CHECK(static_cast<int>(VelocityProfile::ramp) == 1);
  // The commands sdhserial.cpp sends through BinaryAxisCommand, and no others.
  for (const Command c : {Command::v, Command::vel, Command::rvel, Command::pos, Command::state, Command::p, Command::a,
                          Command::tpap, Command::tvav, Command::ilim, Command::power})
    CHECK(has_binary_form(c));
  for (const Command c : {Command::m, Command::stop, Command::vlim, Command::con, Command::ver, Command::temp})
    CHECK_FALSE(has_binary_form(c));
  CHECK(has_text_reply(Command::ver));
  CHECK(has_text_reply(Command::sn));
  CHECK_FALSE(has_text_reply(Command::vlim));
}
