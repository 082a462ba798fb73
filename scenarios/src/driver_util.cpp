#include "driver_util.hpp"

#include "tabor/core/files.hpp"

namespace tabor::scenarios::detail {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) { write_text_file_atomic(path, j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"); }

}  // namespace tabor::scenarios::detail
