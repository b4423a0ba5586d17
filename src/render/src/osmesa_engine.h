#pragma once
// Private: the OSMesa backend of vbi::render::Engine.
#include <memory>

#include "vbi/render/engine.h"

namespace vbi::render {
std::unique_ptr<Engine> make_osmesa_engine(const EngineOptions& options);
/// Loads libOSMesa if need be; throws vbi::Error naming the package if it cannot.
void require_osmesa();
}  // namespace vbi::render
