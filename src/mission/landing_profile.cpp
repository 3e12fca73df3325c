#include "deckland/mission/landing_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace deckland::mission {

void LandingProfile::validate() const {
  for (const LandingProfileField& f : kLandingProfileFields) {
    const double v = this->*f.member;
    if (!(std::isfinite(v) && v >= f.lo && v <= f.hi)) {
      throw std::invalid_argument("LandingProfile." + std::string(f.key) +
                                  ": expected a value in [" + std::to_string(f.lo) + ", " +
                                  std::to_string(f.hi) + "], got " + std::to_string(v));
    }
  }
}

}  // namespace deckland::mission
