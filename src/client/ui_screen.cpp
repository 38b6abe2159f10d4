// SPDX-License-Identifier: Apache-2.0
#include "ui_screen.hpp"

#include <curses.h>

#include <algorithm>
#include <clocale>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sdh::client {

namespace {

constexpr int kLabelColumns = 17;
/// How long ncurses waits after an ESC for the rest of an arrow key's sequence.
constexpr int kEscapeDelay_ms = 25;

short color_pair(Tone tone) {
  switch (tone) {
    case Tone::normal: return 0;
    case Tone::good: return 1;
    case Tone::warning: return 2;
    case Tone::alert: return 3;
  }
  return 0;
}

SCREEN* g_screen = nullptr;

/// The bytes of `text`'s first `columns` characters: UTF-8 lead bytes count, continuation bytes
/// (10xxxxxx) do not. Every character the view writes (°, φ, ±, Δ, μ, ≤, –, arrows) takes one column.
std::size_t bytes_of_columns(std::string_view text, std::size_t columns) {
  std::size_t i = 0;
  for (std::size_t counted = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;
    if (counted++ == columns) break;
  }
  return i;
}

/// `text` cut into lines of at most `width` columns, at blanks where there are any, so a long
/// message (a connection error with its hint) is read whole instead of cut off at the edge.
std::vector<std::string> wrapped(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::string_view rest = text;
  for (std::size_t fits; (fits = bytes_of_columns(rest, width)) < rest.size();) {
    std::size_t cut = rest.rfind(' ', fits);
    if (cut == std::string_view::npos || cut == 0) cut = fits;
    lines.emplace_back(rest.substr(0, cut));
    rest.remove_prefix(cut);
    while (rest.starts_with(' ')) rest.remove_prefix(1);
  }
  lines.emplace_back(rest);
  return lines;
}

}  // namespace

Screen::Screen() {
  std::setlocale(LC_ALL, "");  // UTF-8 for φ, °, ← and →
  // newterm, not initscr: initscr ends the process on a bad terminal instead of reporting it.
  g_screen = newterm(nullptr, stdout, stdin);
  if (g_screen == nullptr) {
    throw std::runtime_error("cannot use this terminal for the full-screen view (TERM?)");
  }
  set_term(g_screen);
  cbreak();  // keys at once; ^C still raises SIGINT, which ends the view cleanly
  noecho();
  keypad(stdscr, TRUE);
  nodelay(stdscr, TRUE);
  set_escdelay(kEscapeDelay_ms);
  curs_set(0);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(1, COLOR_GREEN, -1);
    init_pair(2, COLOR_YELLOW, -1);
    init_pair(3, COLOR_RED, -1);
  }
}

Screen::~Screen() {
  endwin();
  delscreen(g_screen);
  g_screen = nullptr;
}

void Screen::draw(const std::vector<ViewRow>& rows) {
  erase();
  const int width = COLS;
  attron(A_BOLD);
  mvaddnstr(0, 1, "sdh-teleop", width - 1);
  attroff(A_BOLD);
  // addnstr counts bytes; the arrows take three each, so the cut is counted in columns.
  const std::size_t key_columns = static_cast<std::size_t>(std::max(width - 1, 0));
  mvaddnstr(1, 1, kKeyHelp, static_cast<int>(bytes_of_columns(kKeyHelp, key_columns)));
  int y = 3;
  for (const ViewRow& row : rows) {
    if (y >= LINES) break;
    attron(A_BOLD);
    mvaddnstr(y, 1, row.label.c_str(), static_cast<int>(bytes_of_columns(row.label, kLabelColumns - 2)));
    attroff(A_BOLD);
    if (width <= kLabelColumns) {
      ++y;
      continue;
    }
    const short pair = color_pair(row.tone);
    if (pair != 0) attron(COLOR_PAIR(pair));
    for (const std::string& line : wrapped(row.value, static_cast<std::size_t>(width - kLabelColumns))) {
      if (y >= LINES) break;
      mvaddstr(y++, kLabelColumns, line.c_str());
    }
    if (pair != 0) attroff(COLOR_PAIR(pair));
  }
  refresh();
}

std::optional<Key> Screen::read_key() {
  const int ch = getch();
  if (ch == ERR) return std::nullopt;
  const auto action = [](Action a) { return Key{Key::Kind::action, a}; };
  switch (ch) {
    case 'c': return action(Action::close);
    case 'o': return action(Action::open);
    // cw makes the orientation negative: the right arrow turns clockwise (README, Conventions).
    case 'd':
    case KEY_RIGHT: return action(Action::cw);
    case 'a':
    case KEY_LEFT: return action(Action::ccw);
    case 's':
    case ' ': return action(Action::stop);
    case 'x': return action(Action::clear);
    case 'q': return Key{Key::Kind::quit};
    case KEY_RESIZE: return Key{Key::Kind::resize};
    default: return Key{Key::Kind::other};
  }
}

}  // namespace sdh::client
