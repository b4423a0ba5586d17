// The "osmesa" backend of a vbi built without OSMesa's headers (VBI_WITH_OSMESA OFF):
// numbers-only runs work, and asking for frames says what to install.
#include "osmesa_engine.h"
#include "vbi/core/error.h"

namespace vbi::render {

void require_osmesa() {
  throw Error(
      "this vbi was built without OSMesa, so it cannot draw frames: install the Debian "
      "packages libosmesa6-dev and libgl-dev and rebuild, or run without frames "
      "(vbi run --no-render)");
}

std::unique_ptr<Engine> make_osmesa_engine(const EngineOptions&) {
  require_osmesa();
  return nullptr;
}

}  // namespace vbi::render
