#pragma once

#include <string>

namespace accattack {

// The text of a JSON value (nlohmann::json or ordered_json) that never throws on strings that
// are not UTF-8: each invalid byte becomes U+FFFD. acc-attack's own files are refused at load
// when they are not UTF-8 (XmlFile::LoadOwn); SUMO hands over its ids as UTF-8 (Xerces
// transcodes the declared encoding); what is left, text from the system (paths, the command
// line, messages that quote them), is written with the replacement instead of aborting the run
// (nlohmann's type_error.316).
template <class Json>
std::string DumpJson(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

}  // namespace accattack
