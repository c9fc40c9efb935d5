#include "io/ssm_output.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "io/xml_file.h"
#include "util/error.h"

namespace accattack {

namespace {
// A number of SUMO's output, or none for "NA" (an undefined measure) or an absent attribute.
std::optional<double> Number(const XmlFile& xml, const pugi::xml_node& node, const char* name) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a) return std::nullopt;
  const std::string text = a.value();
  if (text == "NA") return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || std::isnan(x)) {
    throw InvalidInput(xml.Where(node) + ": <" + node.name() + "> " + name + "=\"" + text +
                       "\", expected a number or NA");
  }
  return x;
}

std::optional<SsmExtreme> Extreme(const XmlFile& xml, const pugi::xml_node& conflict,
                                  const char* name) {
  const pugi::xml_node node = conflict.child(name);
  if (!node) return std::nullopt;
  const auto value = Number(xml, node, "value");
  const auto time = Number(xml, node, "time");
  if (!value || !time) return std::nullopt;
  SsmExtreme e;
  e.value = *value;
  e.time = *time;
  e.type = static_cast<int>(Number(xml, node, "type").value_or(-1.0));
  return e;
}
}  // namespace

std::vector<SsmConflict> ReadSsmOutput(const std::filesystem::path& file) {
  const XmlFile xml = XmlFile::Load(file);
  std::vector<SsmConflict> out;
  for (const pugi::xml_node& node : xml.DocumentElement().children("conflict")) {
    SsmConflict c;
    c.where = xml.Where(node);
    c.ego = node.attribute("ego").value();
    c.foe = node.attribute("foe").value();
    if (c.ego.empty() || c.foe.empty()) {
      throw InvalidInput(c.where + ": <conflict> without ego or foe");
    }
    c.begin = Number(xml, node, "begin").value_or(NAN);
    c.end = Number(xml, node, "end").value_or(NAN);
    c.min_ttc = Extreme(xml, node, "minTTC");
    c.max_drac = Extreme(xml, node, "maxDRAC");
    c.pet = Extreme(xml, node, "PET");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace accattack
