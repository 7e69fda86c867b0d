// Why a frame draws nothing, in the user's terms (qraster render, compare,
// animate and the main job warn with it when no pixel is shaded).
#pragma once
#include <string>

#include "scene.h"

namespace qr::host {

// From the posed scene in double precision, each triangle is put in one
// class, the first that holds: behind the camera (every vertex nearer than
// its near plane), outside the view (every vertex beyond the same edge of
// it), facing away (its back is towards the camera; back faces are not
// drawn), or too small (it covers no pixel centre). One line, e.g.
// "the mesh is behind the camera (all 12 triangles nearer than its near plane)"
// or "of 12 triangles, 4 behind the camera, 8 outside the view" (every
// object's triangles counted; "every mesh is ..." for a scene of several).
std::string why_nothing_drawn(const Scene& s, int width, int height);

}  // namespace qr::host
