// tools/scene_to_c against the host conversion it prints: the firmware's
// scene (compiled here from scene_to_c's output for the default scene at
// 240x240) holds every field convert_scene gives, element for element, and
// renders the same frames. A field the generator leaves out (as the
// clusters' normal cones once were: zero-initialised, so no cluster was
// ever skipped as facing away on the device) fails here.
#include <gtest/gtest.h>

#include <vector>

#include "convert.h"
#include "qraster/pipeline.h"
#include "scene_data.h"
#include "test_scenes.h"

namespace {

using namespace qr::host;

void expect_same_mesh(const qr::FixedMesh& a, const qr::FixedMesh& b) {
    ASSERT_EQ(a.vertex_count, b.vertex_count);
    ASSERT_EQ(a.triangle_count, b.triangle_count);
    ASSERT_EQ(a.cluster_count, b.cluster_count);
    ASSERT_GT(a.cluster_count, 1);
    for (uint32_t i = 0; i < a.vertex_count; ++i) {
        EXPECT_TRUE(a.positions[i].x == b.positions[i].x && a.positions[i].y == b.positions[i].y &&
                    a.positions[i].z == b.positions[i].z) << "position " << i;
        EXPECT_TRUE(a.normals[i].x == b.normals[i].x && a.normals[i].y == b.normals[i].y && a.normals[i].z == b.normals[i].z)
            << "normal " << i;
    }
    for (uint32_t i = 0; i < 3 * a.triangle_count; ++i) ASSERT_EQ(a.indices[i], b.indices[i]) << "index " << i;
    for (uint32_t i = 0; i < a.triangle_count; ++i) {
        const qr::FacePlane &f = a.faces[i], &g = b.faces[i];
        EXPECT_TRUE(f.n[0] == g.n[0] && f.n[1] == g.n[1] && f.n[2] == g.n[2] && f.normal_chord == g.normal_chord && f.d == g.d)
            << "face " << i;
    }
    int cones = 0;
    for (uint16_t i = 0; i < a.cluster_count; ++i) {
        const qr::Cluster &k = a.clusters[i], &l = b.clusters[i];
        EXPECT_TRUE(k.first == l.first && k.count == l.count && k.centre.x == l.centre.x && k.centre.y == l.centre.y &&
                    k.centre.z == l.centre.z && k.radius == l.radius)
            << "cluster " << i << " bounds";
        EXPECT_TRUE(k.axis[0] == l.axis[0] && k.axis[1] == l.axis[1] && k.axis[2] == l.axis[2] && k.cutoff == l.cutoff)
            << "cluster " << i << " normal cone";
        cones += l.cutoff < (1 << 14);
    }
    EXPECT_GT(cones, 0) << "no cluster has a normal cone narrow enough to face away whole";
    EXPECT_TRUE(a.bound_centre.x == b.bound_centre.x && a.bound_centre.y == b.bound_centre.y &&
                a.bound_centre.z == b.bound_centre.z);
    EXPECT_EQ(a.bound_radius, b.bound_radius);
    EXPECT_EQ(a.max_edge, b.max_edge);
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.first_record, b.first_record);
    for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(a.material.ambient[c] == b.material.ambient[c] && a.material.diffuse[c] == b.material.diffuse[c] &&
                    a.material.specular[c] == b.material.specular[c]) << "material channel " << c;
}

TEST(SceneToC, HoldsWhatTheConversionGives) {
    const auto c = convert_scene(load_gltf_scene(qr::test::default_scene_path()));
    const qr::FixedScene &a = qr_scene::kScene, &b = c->fixed;
    ASSERT_EQ(a.mesh_count, b.mesh_count);
    ASSERT_EQ(a.vertex_count, b.vertex_count);
    ASSERT_EQ(a.triangle_count, b.triangle_count);
    EXPECT_EQ(a.length_frac, b.length_frac);
    for (int k = 0; k < a.mesh_count; ++k) {
        SCOPED_TRACE(k);
        expect_same_mesh(a.meshes[k], b.meshes[k]);
    }
    EXPECT_EQ(a.inv_tan_half_fov_q16, b.inv_tan_half_fov_q16);
    EXPECT_EQ(a.znear, b.znear);
    EXPECT_EQ(a.frame_count, b.frame_count);
    EXPECT_EQ(qr_scene::kWorkspaceBytes, qr::workspace_bytes_all_modes(b));
    EXPECT_EQ(qr_scene::kStripWorkspaceBytes, qr::workspace_strip_bytes_all_modes(b));
    EXPECT_GE(qr_scene::kStripWorkspaceBytes - qr_scene::kWorkspaceBytes, 4 * b.triangle_count);
}

TEST(SceneToC, RendersTheSameFramesWithTheSameWork) {
    const auto c = convert_scene(load_gltf_scene(qr::test::default_scene_path()));
    for (qr::Shading sh : {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong}) {
        struct Out {
            std::vector<qr::pixel_t> color;
            std::vector<qr::depth_t> depth;
            qr::RenderStats st{};
        } out[2];
        const qr::FixedScene* scenes[2] = {&qr_scene::kScene, &c->fixed};
        for (int s = 0; s < 2; ++s) {
            const qr::FixedScene& f = *scenes[s];
            std::vector<uint64_t> memory((qr::workspace_bytes(f, sh) + 7) / 8);
            qr::Workspace work{memory.data(), qr::workspace_bytes(f, sh)};
            qr::SceneGraph graph;
            qr::init_scene_graph(f, &graph);
            out[s].color.assign(240 * 240, 0);
            out[s].depth.assign(240 * 240, 0);
            qr::Target t{240, 240, out[s].color.data(), out[s].depth.data(), 0, 0};
            qr::clear_target(t, qr::pixel_t{});
            ASSERT_TRUE(qr::render(f, graph, sh, t, work, &out[s].st));
        }
        EXPECT_TRUE(out[0].color == out[1].color);
        EXPECT_TRUE(out[0].depth == out[1].depth);
        EXPECT_EQ(out[0].st.culled, out[1].st.culled);
        EXPECT_EQ(out[0].st.rasterized, out[1].st.rasterized);
        EXPECT_GT(out[0].st.shaded, 10000u);
    }
}

}  // namespace
