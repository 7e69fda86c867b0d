// The default scene compiled into qraster-panel where no glTF loader is
// linked (QR_PANEL_ONLY cross builds): the host Scene of assets/bunny.gltf,
// written by panel_scene_gen as exact (hexadecimal) double literals, so the
// program converts and renders exactly what the glTF loader gives.
#pragma once
#include "scene.h"

namespace qr::panel {

qr::host::Scene embedded_default_scene();
extern const char kEmbeddedSceneSource[];  // the glTF file it was generated from

}  // namespace qr::panel
