// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace magex::viz::detail {

/// The viewer page's HTML, style and script, with two tokens that html_view replaces: `@TITLE@`
/// (HTML-escaped title) and `@DATA@` (the JSON the script reads from the element
/// `magex-data`). The script follows EpisodeTimeline's rules for poses, distances, targets and
/// coverage. It uses no network, no external file and no library.
std::string_view view_page_template();

}  // namespace magex::viz::detail
