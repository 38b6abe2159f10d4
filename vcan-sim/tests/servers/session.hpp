// SPDX-License-Identifier: Apache-2.0
#pragma once
// A host session against the servers, for every transport: the daemon's side (sdh2::Exchange,
// dsacon::Client) and the emulator's side ticked together on one simulated or real clock.

#include "sdh/link/byte_channel.hpp"
#include "sdh/link/dsacon_client.hpp"
#include "sdh/link/sdh2_exchange.hpp"
#include "sdh/sim/dsacon_server.hpp"
#include "sdh/sim/sdh2_server.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <functional>
#include <optional>

namespace sim_test {

/// Ticks whatever `tick(now_s)` does until `done()` or `timeout_s` of the clock has passed;
/// returns whether done() became true.
inline bool run_until(double& now_s, double step_s, double timeout_s, const std::function<void(double)>& tick,
                      const std::function<bool()>& done) {
  const double end_s = now_s + timeout_s;
  while (now_s < end_s) {
    tick(now_s);
    if (done()) return true;
    now_s += step_s;
  }
  return false;
}

/// Submits `request` and ticks until its result comes back.
inline std::optional<sdh::sdh2::Result> call(sdh::sdh2::Exchange& exchange, const sdh::sdh2::Request& request,
                                             double& now_s, double step_s, const std::function<void(double)>& tick,
                                             sdh::link::ByteChannel& host) {
  REQUIRE(exchange.submit(request));
  std::optional<sdh::sdh2::Result> result;
  run_until(
      now_s, step_s, 10.0,
      [&](double t) {
        tick(t);
        if (auto r = exchange.poll(t, host)) result = r;
      },
      [&] { return result.has_value(); });
  return result;
}

/// The library's connect sequence, then a session of moves and reads in binary. Checks as it
/// goes; `plant` is the fake behind the server.
template <class Plant>
void sdh2_bring_up_and_session(sdh::sdh2::Exchange& exchange, sdh::link::ByteChannel& host, Plant& plant, double& now_s,
                               double step_s, const std::function<void(double)>& tick) {
  using namespace sdh::sdh2;
  exchange.request_resync();
  auto ver = call(exchange, ascii_read_request(Command::ver, 1), now_s, step_s, tick, host);
  REQUIRE(ver);
  REQUIRE(ver->outcome == Outcome::completed);
  CHECK(ver->reply.text_view() == "0.0.3.3");
  auto vlim = call(exchange, ascii_read_request(Command::vlim, 2), now_s, step_s, tick, host);
  REQUIRE(vlim);
  REQUIRE(vlim->outcome == Outcome::completed);
  CHECK(vlim->reply.value_count == 7);
  CHECK(vlim->reply.values[0] == Catch::Detail::Approx(83));
  auto alim = call(exchange, ascii_read_request(Command::alim, 3), now_s, step_s, tick, host);
  REQUIRE(alim);
  CHECK(alim->reply.values[2] == Catch::Detail::Approx(1500));
  auto con = call(exchange, ascii_read_request(Command::con, 4), now_s, step_s, tick, host);
  REQUIRE(con);
  CHECK(con->reply.values[0] == Catch::Detail::Approx(0));

  for (int step = 0; step < 5; ++step) {
    const double bend_deg = 5.0 * step;
    const std::array<double, 7> targets{90, bend_deg, -bend_deg, 0, 0, bend_deg, -bend_deg};
    auto p = call(exchange, binary_write_request(Command::p, targets, 10), now_s, step_s, tick, host);
    REQUIRE(p);
    REQUIRE(p->outcome == Outcome::completed);
    auto m = call(exchange, binary_read_request(Command::m, 11), now_s, step_s, tick, host);
    REQUIRE(m);
    REQUIRE(m->outcome == Outcome::completed);
    CHECK(m->reply.values[0] == Catch::Detail::Approx(plant.move_duration_s));
    auto pos = call(exchange, binary_read_request(Command::pos, 12), now_s, step_s, tick, host);
    REQUIRE(pos);
    REQUIRE(pos->outcome == Outcome::completed);
    CHECK(pos->reply.values[1] == Catch::Detail::Approx(bend_deg));
    CHECK(pos->reply.values[6] == Catch::Detail::Approx(-bend_deg));
    auto state = call(exchange, binary_read_request(Command::state, 13), now_s, step_s, tick, host);
    REQUIRE(state);
    CHECK(state->outcome == Outcome::completed);
  }
  // A target beyond p_max is refused, asked once more (no CRC vouches for the status on CAN and
  // TCP), refused again, and not retried further.
  const std::array<double, 7> too_far{90, 95, 0, 0, 0, 0, 0};
  auto refused = call(exchange, binary_write_request(Command::p, too_far, 20), now_s, step_s, tick, host);
  REQUIRE(refused);
  CHECK(refused->outcome == Outcome::firmware_error);
  CHECK(refused->firmware_code == ReturnCode::range_error);
  CHECK(refused->attempts == 2);
  CHECK(plant.moves == 5);
}

/// The library's DSACON bring-up through to streaming, then a frame with the plant's texels.
template <class Plant>
void dsacon_bring_up(sdh::dsacon::Client& client, Plant& plant, double& now_s, double step_s, double timeout_s,
                     const std::function<void(double)>& tick) {
  using namespace sdh::dsacon;
  REQUIRE(run_until(now_s, step_s, timeout_s, tick,
                    [&] { return client.state() == ClientState::streaming && client.latest_frame() != nullptr; }));
  CHECK(client.sensor_info().nb_matrices == 6);
  CHECK(client.matrix_info(1).cells_y == 13);
  CHECK(client.matrix_info(0).cells_y == 14);
  CHECK(client.layout().texel_count() == 486);
  const std::uint64_t frames_before = client.counters().frames;
  plant.texels[200] = 1111;
  REQUIRE(run_until(now_s, step_s, 1.0, tick, [&] { return client.counters().frames >= frames_before + 3; }));
  CHECK(client.latest_frame()->texels[200] == 1111);
  CHECK(client.latest_frame()->texels[201] == plant.texels[201]);
}

}  // namespace sim_test
