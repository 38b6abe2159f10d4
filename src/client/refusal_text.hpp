// SPDX-License-Identifier: Apache-2.0
#pragma once
// A refusal as the operator reads it. Four say the object has reached a limit of the hand or of
// the method, and no further press the same way will go: "limit: friction cone". The others say
// why this press did not go while the next one may: "refused: slipped, waiting for a still grip".

#include <string>
#include <string_view>

namespace sdh::client {

/// The text for a refusal's name as the daemon sends it (include/sdh/codes.hpp); a name this client
/// does not know is shown as "refused: NAME".
std::string refusal_text(std::string_view name);

/// The refusal's name in an `err 6` reply's message: the word after its last "refused: ", or the
/// whole message ("cw 1 refused: friction" → "friction").
std::string_view refusal_of_message(std::string_view message);

}  // namespace sdh::client
