// The formulae's reports (SPEC 8) as `demcrete formula` prints them and the
// Python module returns them: one JSON object, the inputs then the results.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/formulae.hpp"

namespace demcrete {

// "flat", "hemispherical", "ogive", and back (`demcrete formula --nose`, the Python
// module's nose=): an unknown name throws InputError for "--nose".
const char* nose_shape_name(NoseShape nose);
NoseShape parse_nose_shape(const std::string& text);

// Li & Chen's penetration for `input`. Throws InputError on invalid input or a
// non-finite result.
nlohmann::ordered_json li_chen_report(const LiChenInput& input);

// Fullard's ballistic limit for `input`; with a striking velocity, how it
// compares and the mass whose limit it is. Throws InputError as li_chen_report.
nlohmann::ordered_json fullard_report(const FullardInput& input, std::optional<double> velocity_m_s);

}  // namespace demcrete
