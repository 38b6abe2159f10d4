// SPDX-License-Identifier: Apache-2.0
#include "ui_model.hpp"

#include "refusal_text.hpp"
#include "reply.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace sdh::client {

const char* const kKeyHelp = "c close  o open  a/← ccw  d/→ cw  s/space stop  x clear faults  q quit";

namespace {

constexpr const char* kAbsent = "–";  // an en dash: the daemon did not send this field

std::string fixed(const std::optional<double>& v, int decimals, const char* unit = "") {
  if (!v) return kAbsent;
  if (std::isnan(*v)) return "nan";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f%s", decimals, *v, unit);
  return buffer;
}

std::string text(const std::optional<std::string>& v) { return v ? *v : kAbsent; }

std::string yes_no(const std::optional<bool>& v) { return v ? (*v ? "yes" : "no") : kAbsent; }

template <std::size_t N>
std::string angles(const std::optional<std::array<double, N>>& v) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i) out += "  ";
    out += fixed(v ? std::optional<double>((*v)[i]) : std::nullopt, 2, "°");
  }
  return out;
}

/// "  stale" after a value fed by readings too old to act on.
std::string stale_mark(bool stale) { return stale ? "  stale" : ""; }

std::string at_time(const std::optional<TelemetryRecord>& t) {
  return t && t->time_s ? " at " + fixed(t->time_s, 2, " s") : "";
}

std::string command_text(const Request& request) {
  std::string line = to_line(request);
  line.pop_back();
  return line;
}

/// Q of "cw N queued=Q", if the reply has it.
std::optional<int> queued_of(std::string_view ok_text) {
  const std::size_t at = ok_text.find("queued=");
  if (at == std::string_view::npos) return std::nullopt;
  const std::string_view digits = ok_text.substr(at + 7);
  int q = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), q);
  if (ec != std::errc{} || end == digits.data()) return std::nullopt;
  return q;
}

}  // namespace

std::vector<Request> UiModel::on_connected() {
  connected_ = true;
  changed_ = true;
  failed_attempts_ = 0;
  connection_text_ = "connected to " + socket_path_;
  const std::vector<Request> first{Request{Verb::status, 1, /*json=*/true}, Request{Verb::watch}};
  for (const Request& r : first) matcher_.sent(r);
  return first;
}

void UiModel::on_disconnected(const std::string& reason) {
  connected_ = false;
  changed_ = true;
  telemetry_.reset();
  queued_steps_ = 0;
  connection_text_ = "connection lost: " + reason;
  const std::size_t lost = matcher_.forget_waiting();
  if (lost > 0) set_error(std::to_string(lost) + " command(s) got no reply: the connection was lost");
}

void UiModel::on_unreachable(const std::string& reason) {
  changed_ = true;
  ++failed_attempts_;
  connection_text_ = "daemon not reachable, retrying (attempt " + std::to_string(failed_attempts_) + "): " + reason;
}

int UiModel::waiting_turn_steps() const { return queued_steps_ + matcher_.unanswered_turn_steps(); }

std::optional<Request> UiModel::on_action(Action action) {
  Request r;
  switch (action) {
    case Action::close: r.verb = Verb::close; break;
    case Action::open: r.verb = Verb::open; break;
    case Action::cw: r.verb = Verb::cw; break;
    case Action::ccw: r.verb = Verb::ccw; break;
    case Action::stop: r.verb = Verb::stop; break;
    case Action::clear: r.verb = Verb::clear; break;
  }
  if (!connected_) {
    set_error(command_text(r) + " not sent: the daemon is not reachable");
    return std::nullopt;
  }
  if (is_turn(r.verb) && waiting_turn_steps() >= kMaxWaitingTurnSteps) {
    ++skipped_turn_keys_;
    changed_ = true;
    return std::nullopt;
  }
  // A new command: the last refusal answered the one before.
  refusal_.clear();
  changed_ = true;
  matcher_.sent(r);
  return r;
}

void UiModel::on_send_failed(const Request& request, const std::string& reason) {
  set_error(command_text(request) + " not sent: " + reason);
}

void UiModel::on_line(std::string_view line) {
  const Match m = matcher_.on_line(line);
  switch (m.outcome) {
    case MatchOutcome::answered: return on_reply(m);
    case MatchOutcome::mismatched:
      return set_error("reply '" + std::string(line) + "' does not answer '" + command_text(*m.request) + "'");
    case MatchOutcome::unsolicited: return set_error("a reply to no command: '" + std::string(line) + "'");
    case MatchOutcome::telemetry: return on_telemetry(line);
  }
}

void UiModel::on_reply(const Match& m) {
  changed_ = true;
  const std::string command = command_text(*m.request);
  if (m.line.kind == LineKind::err && m.line.error_code == kErrRefused) {
    // A refusal is the core's answer, a limit reached or a press that could not go now, not a
    // fault of the connection or of the daemon: it reads as what it says, not as an error.
    refusal_ = refusal_text(refusal_of_message(m.line.text));
    last_reply_ = {command + ": " + refusal_, now_s_};
    return;
  }
  if (m.line.kind == LineKind::err) {
    const std::string message = std::string(m.line.text);
    last_reply_ = {command + ": err " + std::to_string(m.line.error_code), now_s_};
    set_error(command + ": err " + std::to_string(m.line.error_code) + " " + error_code_name(m.line.error_code) +
              (message.empty() ? "" : ": " + message));
    return;
  }
  // The view asked for status --json for the limits alone: a kilobyte of JSON is no reply to read.
  if (m.request->verb == Verb::status) {
    limits_ = parse_daemon_limits(m.line.text);
    return;
  }
  last_reply_ = {command + ": ok " + std::string(m.line.text), now_s_};
  if (is_turn(m.request->verb)) {
    if (const auto q = queued_of(m.line.text)) queued_steps_ = *q;
  }
}

void UiModel::on_telemetry(std::string_view line) {
  TelemetryParse parsed = parse_telemetry_line(line);
  if (!parsed.record) {
    ++bad_telemetry_lines_;
    return set_error("telemetry line skipped (" + parsed.error + ")");
  }
  changed_ = true;
  telemetry_ = std::move(parsed.record);
  telemetry_at_s_ = now_s_;
  orientation_.on_record(*telemetry_);
  if (telemetry_->queued_steps) queued_steps_ = static_cast<int>(*telemetry_->queued_steps);
  if (telemetry_->refusal && *telemetry_->refusal != "none") {
    refusal_ = refusal_text(*telemetry_->refusal) + at_time(telemetry_);
  }
  if (telemetry_->event && *telemetry_->event != "none") {
    last_event_ = *telemetry_->event + at_time(telemetry_);
  }
}

void UiModel::set_error(std::string text) {
  last_error_ = {std::move(text), now_s_};
  changed_ = true;
}

void UiModel::set_time(double now_s) {
  const auto expires = [&](const Message& m, double for_s) {
    return !m.text.empty() && m.at_s + for_s > now_s_ && m.at_s + for_s <= now_s;
  };
  // Redrawn when a message goes, and while a link is stale, so its age counts on.
  if (expires(last_reply_, kReplyShown_s) || expires(last_error_, kErrorShown_s)) changed_ = true;
  now_s_ = now_s;
  if (telemetry_ && (stale(telemetry_->joints_age_s) || stale(telemetry_->tactile_age_s))) changed_ = true;
}

std::string UiModel::shown(const Message& message, double for_s) const {
  if (message.text.empty() || now_s_ - message.at_s >= for_s) return "none";
  return message.text;
}

double UiModel::stale_after_s() const {
  return limits_ && limits_->max_input_age_s ? *limits_->max_input_age_s : kDefaultStaleAfter_s;
}

std::optional<double> UiModel::age_now(const std::optional<double>& age_in_record) const {
  if (!age_in_record) return std::nullopt;
  return *age_in_record + (now_s_ - telemetry_at_s_);
}

bool UiModel::stale(const std::optional<double>& age_in_record) const {
  const std::optional<double> age = age_now(age_in_record);
  // NaN: no reading yet, as stale as can be.
  return age && !(*age <= stale_after_s());
}

std::vector<ViewRow> UiModel::rows() const {
  // Every row is always there, with dashes for what is not known, so nothing jumps around; each
  // fits one line of an 80-column screen in the common case (63 columns after the labels).
  static const TelemetryRecord kNothing;
  const TelemetryRecord& t = telemetry_ ? *telemetry_ : kNothing;
  const bool grasped = t.grasped.value_or(false);
  const bool joints_stale = telemetry_ && stale(t.joints_age_s);
  const bool tactile_stale = telemetry_ && stale(t.tactile_age_s);
  std::vector<ViewRow> rows;
  rows.push_back({"daemon", connection_text_, connected_ ? Tone::good : Tone::alert});
  rows.push_back({"state",
                  connected_ && !telemetry_
                      ? "waiting for telemetry"
                      : text(t.state) + "   grasped " + yes_no(t.grasped) + "   command " + text(t.command),
                  Tone::normal});

  // The estimate with how far it may be off, carried across the daemon's fresh starts where the
  // grasp is the same; one the core no longer trusts, or one that restarted, is worth the eye.
  const OrientationShown phi = telemetry_ ? orientation_.shown() : OrientationShown{};
  const bool untrusted = grasped && !phi.trusted;
  std::string orientation = fixed(phi.deg, 2, "°");
  if (phi.uncertainty_deg && grasped) {
    orientation += " ± " + fixed(phi.uncertainty_deg, 1, "°") + (untrusted ? "  not trusted" : "");
  }
  if (!phi.note.empty()) orientation += "  " + phi.note;
  const bool phi_stale = grasped && (joints_stale || tactile_stale);
  orientation += stale_mark(phi_stale);
  rows.push_back(
      {"orientation φ", orientation, untrusted || phi.restarted || phi_stale ? Tone::warning : Tone::normal});

  const auto pad = [&](std::size_t i) {
    return t.pad_force_n ? std::optional<double>((*t.pad_force_n)[i]) : std::nullopt;
  };
  rows.push_back({"forces",
                  "pads 0 / 2 " + fixed(pad(0), 2) + " / " + fixed(pad(1), 2, " N") + "  grasp " +
                      fixed(t.grasp_force_n, 2, " N") + "  squeeze " + fixed(t.squeeze_mm, 2, " mm") +
                      stale_mark(tactile_stale),
                  tactile_stale ? Tone::warning : Tone::normal});

  // The band the grip is held in now, raised by slips; a grasp force outside it is worth the eye.
  std::string band = kAbsent;
  Tone band_tone = Tone::normal;
  if (t.force_band_n) {
    const auto [low, high] = *t.force_band_n;
    band = fixed(low, 2) + "–" + fixed(high, 2, " N");
    if (t.grip_raise_n && *t.grip_raise_n > 0.0) band += "  raised " + fixed(t.grip_raise_n, 2, " N") + " by slips";
    if (grasped && t.grasp_force_n && !(low <= *t.grasp_force_n && *t.grasp_force_n <= high)) {
      band += "  force outside";
      band_tone = Tone::warning;
    }
  }
  rows.push_back({"force band", band + stale_mark(tactile_stale && t.force_band_n),
                  tactile_stale && t.force_band_n ? Tone::warning : band_tone});

  // Holding while the current configuration fails the friction check is worth the eye.
  const bool slipping = grasped && !t.s_g.value_or(true);
  rows.push_back({"S_F / S_G", yes_no(t.s_f) + " / " + yes_no(t.s_g) + stale_mark(tactile_stale),
                  slipping || tactile_stale ? Tone::warning : Tone::normal});
  rows.push_back(
      {"joints 1 2 5 6", angles(t.joints_deg) + stale_mark(joints_stale), joints_stale ? Tone::warning : Tone::normal});
  rows.push_back({"targets", angles(t.targets_deg), Tone::normal});

  std::string faults = kAbsent;
  Tone faults_tone = Tone::normal;
  if (t.faults && t.faults->empty()) {
    faults = "none";
    faults_tone = Tone::good;
  } else if (t.faults) {
    faults.clear();
    for (const std::string& f : *t.faults) faults += (faults.empty() ? "" : ", ") + f;
    faults += "   (x clears them once their cause is gone)";
    faults_tone = Tone::alert;
  }
  rows.push_back({"faults", faults, faults_tone});

  // A link whose data is too old to act on says `stale` with the age, whatever its state.
  const auto link = [&](const char* name, const std::optional<std::string>& state, const std::optional<double>& age) {
    const std::optional<double> now = age_now(age);
    const std::string head = std::string(name) + " ";
    if (now && std::isnan(*now)) return head + text(state) + ", no data yet";
    if (telemetry_ && stale(age)) return head + "stale " + fixed(now, 1, " s");
    return head + text(state) + " " + fixed(now, 3, " s");
  };
  Tone links_tone = Tone::normal;
  if (t.joint_link || t.tactile_link) {
    const bool up = t.joint_link.value_or("") == "up" && t.tactile_link.value_or("") == "up";
    links_tone = up && !joints_stale && !tactile_stale ? Tone::good : Tone::warning;
  }
  rows.push_back(
      {"links", link("joint", t.joint_link, t.joints_age_s) + "   " + link("tactile", t.tactile_link, t.tactile_age_s),
       links_tone});

  // What the first command will do, since bring-up moves nothing.
  std::string axes = text(t.axes);
  Tone axes_tone = Tone::normal;
  if (t.axes == "off") {
    axes = "off: c or o powers them and turns the base to opposed first";
    axes_tone = Tone::warning;
  } else if (t.axes == "powering") {
    axes = "powering, the base turning to opposed";
    // The close or open that asked for it, answered already, runs once they are ready.
    if (t.after_axes && *t.after_axes != "none") axes += "; then " + *t.after_axes;
  } else if (t.axes == "ready") {
    axes = "powered, opposed";
    axes_tone = Tone::good;
  }
  rows.push_back({"axes", axes, axes_tone});

  // The configured limits each press works within, as the daemon reported them.
  std::string limits = kAbsent;
  if (limits_) {
    const DaemonLimits& l = *limits_;
    limits = "Δφ " + fixed(l.turn_step_deg, 2, "°") + "/step  μ " + fixed(l.friction_coefficient, 2) + "  squeeze ≤ " +
             fixed(l.max_squeeze_mm, 1, " mm") + "  grip ≤ " + fixed(l.max_grip_force_n, 1, " N");
  }
  rows.push_back({"limits", limits, Tone::normal});

  std::string queued = std::to_string(queued_steps_) + " turn step(s)";
  if (limits_ && limits_->max_queued_steps) queued += " of " + std::to_string(*limits_->max_queued_steps);
  if (skipped_turn_keys_ > 0) {
    queued += "   (" + std::to_string(skipped_turn_keys_) + " key(s) not sent while " +
              std::to_string(kMaxWaitingTurnSteps) + " waited)";
  }
  rows.push_back({"queued", queued, Tone::normal});
  rows.push_back({"refusal", refusal_.empty() ? "none" : refusal_, refusal_.empty() ? Tone::normal : Tone::warning});
  rows.push_back({"last event", last_event_.empty() ? "none" : last_event_, Tone::normal});
  rows.push_back({"last reply", shown(last_reply_, kReplyShown_s), Tone::normal});
  const std::string error = shown(last_error_, kErrorShown_s);
  rows.push_back({"last error", error, error == "none" ? Tone::normal : Tone::alert});
  return rows;
}

}  // namespace sdh::client
