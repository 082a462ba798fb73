#pragma once
// Messages to the user on stderr that never end a run.
//
// A long `tabor run` whose stderr is a pipe (`tabor run x.toml 2>&1 | tee log`, a closed ssh
// connection) must not die when the reader goes away: the run ignores SIGPIPE (see run_scenario) and
// writes its progress and warnings through `eprint`, which drops the text when the write fails
// (EPIPE) instead of throwing as fmt::print(FILE*) does. The results still go to OUT/.
#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace tabor {

/// fmt::print(stderr, ...) that ignores write errors (a closed pipe): the message is lost, the run goes on.
template <class... Args>
void eprint(fmt::format_string<Args...> format, Args&&... args) {
    const std::string text = fmt::format(format, std::forward<Args>(args)...);
    if (std::fwrite(text.data(), 1, text.size(), stderr) != text.size()) std::clearerr(stderr);
}

}  // namespace tabor
