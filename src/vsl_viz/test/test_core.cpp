// Unit tests of the ROS-free core: map frame, gantry table, marker content, palette, the paper's
// rule, the warnings and the parameters' ranges.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "vsl_viz/core/drive_markers_config.h"
#include "vsl_viz/core/drive_scene.h"
#include "vsl_viz/core/gantry_table.h"
#include "vsl_viz/core/local_map_frame.h"

using namespace vsl_viz;

namespace {
const std::string kData = GPS2VSL_DATA_DIR;  // the corridor tables of gps2vsl

const MarkerSpec* findMarker(const std::vector<MarkerSpec>& ms, const std::string& ns, int id) {
  for (const auto& m : ms)
    if (m.ns == ns && m.id == id) return &m;
  return nullptr;
}
int countNs(const std::vector<MarkerSpec>& ms, const std::string& ns) {
  int n = 0;
  for (const auto& m : ms) n += m.ns == ns;
  return n;
}
}  // namespace

TEST(LocalMapFrame, OriginIsZeroAndNorthIsY) {
  LocalMapFrame frame;
  const auto o = frame.toMap(kCorridorOriginLatitudeDeg, kCorridorOriginLongitudeDeg);
  EXPECT_NEAR(o.norm(), 0.0, 1e-6);
  // 0.01 degree of latitude at 36 N is 1109.6 m (WGS84 meridian arc).
  const auto n = frame.toMap(kCorridorOriginLatitudeDeg + 0.01, kCorridorOriginLongitudeDeg);
  EXPECT_NEAR(n.x(), 0.0, 0.01);
  EXPECT_NEAR(n.y(), 1109.6, 0.5);
  // 0.01 degree of longitude at 36.02 N: 111.32 km * cos(36.02 deg) / 100 = 900.6 m east.
  const auto e = frame.toMap(kCorridorOriginLatitudeDeg, kCorridorOriginLongitudeDeg + 0.01);
  EXPECT_NEAR(e.x(), 900.6, 1.0);
  EXPECT_EQ(e.z(), 0.0);
  const auto back = frame.toGeodetic(Eigen::Vector3d(e.x(), e.y(), 0.0));
  EXPECT_NEAR(back.x(), kCorridorOriginLatitudeDeg, 1e-6);
  EXPECT_NEAR(back.y(), kCorridorOriginLongitudeDeg + 0.01, 1e-6);
}

TEST(GantryTable, ShippedTableHasTheCorridorsGantries) {
  LocalMapFrame frame;
  const auto table = GantryTable::load(kData + "/gantries.csv", frame);
  ASSERT_EQ(table.gantries().size(), 67u);
  int east = 0;
  for (const auto& g : table.gantries()) {
    east += g.direction == gps2vsl::Direction::East;
    EXPECT_GE(g.mile_marker, 53.0);
    EXPECT_LE(g.mile_marker, 70.5);
    // Every gantry within ~15 km of the corridor origin.
    EXPECT_LT(g.map_m.head<2>().norm(), 16000.0) << g.vsl_id;
  }
  EXPECT_EQ(east, 33);
  // Gantry 21: eastbound at calculated MM 63.76 = (36.0007096, -86.6050394) on the mm line;
  // gps2vsl's table gave its longitude as -86.60511.
  const Gantry* g21 = table.find(21);
  ASSERT_NE(g21, nullptr);
  EXPECT_EQ(g21->direction, gps2vsl::Direction::East);
  EXPECT_NEAR(g21->latitude_deg, 36.0007096, 1e-7);
  EXPECT_NEAR(g21->longitude_deg, -86.60511, 2e-4);
  EXPECT_EQ(table.find(999), nullptr);
}

TEST(GantryTable, NearFiltersByDirectionAndSortsByDistance) {
  LocalMapFrame frame;
  const auto table = GantryTable::load(kData + "/gantries.csv", frame);
  const Gantry* g21 = table.find(21);
  const auto east = table.near(g21->map_m + Eigen::Vector3d(100, 0, 0), 1500.0, gps2vsl::Direction::East);
  ASSERT_GE(east.size(), 2u);
  EXPECT_EQ(east.front()->vsl_id, 21);
  for (size_t i = 1; i < east.size(); ++i) {
    EXPECT_EQ(east[i]->direction, gps2vsl::Direction::East);
    EXPECT_LE((east[i - 1]->map_m - g21->map_m).norm() - 100.0, (east[i]->map_m - g21->map_m).norm() + 100.0);
  }
  const auto both = table.near(g21->map_m, 1500.0, gps2vsl::Direction::Unknown);
  EXPECT_GT(both.size(), east.size());  // the westbound gantries across the median
  EXPECT_TRUE(table.near(Eigen::Vector3d(1e6, 0, 0), 1500.0, gps2vsl::Direction::Unknown).empty());
}

TEST(GantryTable, MalformedInputNamesTheLine) {
  LocalMapFrame frame;
  const std::string header = "vsl_id,direction,mile_marker,latitude_deg,longitude_deg\n";
  try {
    GantryTable::fromCsv(header + "1,e,53.1,36.1,-86.7\n2,north,54.0,36.1,-86.7\n", frame);
    FAIL() << "accepted direction 'north'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GantryTable::fromCsv(header + "1,e,53.1,36.1\n", frame), std::runtime_error);
  EXPECT_THROW(GantryTable::fromCsv(header + "1,e,53.1,abc,-86.7\n", frame), std::runtime_error);
  EXPECT_THROW(GantryTable::fromCsv(header + "1,e,53.1,136.1,-86.7\n", frame), std::runtime_error);
  EXPECT_THROW(GantryTable::fromCsv(header + "1,e,53.1,36.1,-86.7\n1,w,53.1,36.1,-86.7\n", frame),
               std::runtime_error);
  EXPECT_THROW(GantryTable::fromCsv(header, frame), std::runtime_error);
  EXPECT_THROW(GantryTable::load("/nonexistent/gantries.csv", frame), std::runtime_error);
}

TEST(MileMarkerLine, PointsNearAreAContiguousRunAroundTheCar) {
  LocalMapFrame frame;
  const auto line = MileMarkerLine::load(kData + "/mm_locations.csv", frame);
  ASSERT_GT(line.points().size(), 1700u);
  const auto origin = frame.toMap(kCorridorOriginLatitudeDeg, kCorridorOriginLongitudeDeg);
  const auto near = line.pointsNear(origin, 200.0);
  // 0.01 mile = 16.1 m spacing: ~2 x 200 / 16.1 = 24-25 points.
  EXPECT_GE(near.size(), 23u);
  EXPECT_LE(near.size(), 26u);
  for (const auto& p : near) EXPECT_LE(p.head<2>().norm(), 200.0);
  EXPECT_TRUE(line.pointsNear(Eigen::Vector3d(50000, 50000, 0), 200.0).empty());
}

class DriveSceneTest : public ::testing::Test {
 protected:
  DriveSceneTest()
      : frame_(),
        scene_(DriveScene::Config{}, GantryTable::load(kData + "/gantries.csv", frame_),
               MileMarkerLine::load(kData + "/mm_locations.csv", frame_)) {}

  RadarCycleInput radar() const {
    RadarCycleInput r;
    r.t_s = 100.0;
    for (int i = 0; i < 16; ++i) r.tracks.push_back({i, false, 0.0, 0.0, 0.0});
    r.tracks[0] = {0, true, 35.0, 0.3, -1.0};   // the lead, slower
    r.tracks[3] = {3, true, 20.0, 3.7, 2.0};    // faster, left lane
    r.tracks[7] = {7, true, 60.0, -3.6, -4.0};  // slower, right lane
    return r;
  }

  LocalMapFrame frame_;
  DriveScene scene_;
};

TEST_F(DriveSceneTest, TracksArePlacedColouredAndLabelled) {
  scene_.setRadar(radar());
  scene_.setEgoSpeed(100.0, 25.0);
  const auto ms = scene_.trackMarkers();
  ASSERT_EQ(ms.size(), 6u);  // a box and a label for each valid track
  EXPECT_EQ(countNs(ms, "tracks"), 3);
  const MarkerSpec* t3 = findMarker(ms, "tracks", 3);
  ASSERT_NE(t3, nullptr);
  EXPECT_EQ(t3->frame_id, "radar");
  EXPECT_DOUBLE_EQ(t3->position_m.x(), 20.0 + 2.25);  // box behind the rear the radar sees
  EXPECT_DOUBLE_EQ(t3->position_m.y(), 3.7);
  EXPECT_EQ(t3->color, colors::kFasterTrack);
  EXPECT_EQ(findMarker(ms, "tracks", 7)->color, colors::kSlowerTrack);
  EXPECT_EQ(findMarker(ms, "tracks", 0)->color, colors::kSlowerTrack);  // no lead given
  // 27 m/s = 60.4 mph, 21 m/s = 47.0 mph.
  EXPECT_EQ(findMarker(ms, "track_labels", 3)->text, "60 mph");
  EXPECT_EQ(findMarker(ms, "track_labels", 7)->text, "47 mph");
  EXPECT_EQ(findMarker(ms, "tracks", 5), nullptr);
}

TEST_F(DriveSceneTest, LeadIsHighlighted) {
  scene_.setRadar(radar());
  scene_.setLead({100.0, true, 36.5, -1.0});
  EXPECT_EQ(scene_.leadTrackIndex(), 0);
  const auto ms = scene_.trackMarkers();
  EXPECT_EQ(findMarker(ms, "tracks", 0)->color, colors::kLead);
  // Without ego speed the labels are relative speeds.
  EXPECT_EQ(findMarker(ms, "track_labels", 0)->text, "-1.0 m/s");
  const auto lead = scene_.leadMarkers();
  ASSERT_EQ(lead.size(), 2u);
  EXPECT_EQ(lead[1].text, "lead 36 m  -1.0 m/s");
  // A lead outside the gates of every track: the box, but no track highlighted.
  scene_.setLead({100.0, true, 45.0, -1.0});
  EXPECT_EQ(scene_.leadTrackIndex(), -1);
  scene_.setLead({100.0, false, 252.0, 0.0});
  EXPECT_TRUE(scene_.leadMarkers().empty());
}

TEST_F(DriveSceneTest, GantriesNearTheCarShowTheirLimits) {
  const Gantry* g21 = scene_.gantryTable().find(21);
  const Gantry* g22 = scene_.gantryTable().find(22);
  ASSERT_NE(g22, nullptr);
  EXPECT_TRUE(scene_.gantryMarkers().empty());  // no pose yet
  scene_.setPose({50.0, g21->map_m + (g22->map_m - g21->map_m) * 0.3, 0.0});
  VslInput vsl;
  vsl.t_s = 40.0;
  vsl.in_corridor = true;
  vsl.direction = gps2vsl::Direction::East;
  vsl.gantry_id = 21;
  vsl.posted_limit_mph = 55.0;
  vsl.valid = true;
  scene_.setVsl(vsl);
  vsl.t_s = 50.0;
  vsl.gantry_id = 22;
  vsl.posted_limit_mph = 45.0;
  scene_.setVsl(vsl);
  const auto ms = scene_.gantryMarkers();
  const MarkerSpec* l21 = findMarker(ms, "gantry_labels", 21);
  const MarkerSpec* l22 = findMarker(ms, "gantry_labels", 22);
  ASSERT_NE(l21, nullptr);
  ASSERT_NE(l22, nullptr);
  EXPECT_EQ(l22->text, "gantry 22\n45 mph");
  EXPECT_EQ(l22->color, colors::kActiveGantry);
  EXPECT_EQ(l22->frame_id, "map");
  EXPECT_EQ(l21->text, "gantry 21\n55 mph (10 s ago)");
  EXPECT_EQ(l21->color, colors::kOtherGantry);
  EXPECT_DOUBLE_EQ(findMarker(ms, "gantries", 22)->position_m.x(), g22->map_m.x());
  for (const auto& m : ms) {
    const Gantry* g = scene_.gantryTable().find(m.id);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->direction, gps2vsl::Direction::East);  // only the carriageway the car is on
  }
  // An invalid (stale) limit of the relevant gantry is shown grey.
  vsl.valid = false;
  scene_.setVsl(vsl);
  EXPECT_EQ(findMarker(scene_.gantryMarkers(), "gantry_labels", 22)->color, colors::kOtherGantry);
}

TEST_F(DriveSceneTest, PanelShowsModeAndSpeeds) {
  ControllerInput c;
  c.mode = 3;
  c.engaged = true;
  c.v_ego_mps = 24.9;
  c.v_pr_mps = 29.14;
  c.v_pr_valid = true;
  c.v_vsl_mps = 26.8224;  // 60 mph
  c.vsl_valid = true;
  c.v_des_mps = 25.14;
  EXPECT_EQ(DriveScene::panelText(c),
            "Middleway\nv_vsl 26.8 m/s  60 mph\nv_pr  29.1 m/s  65 mph\nv_des 25.1 m/s  56 mph\n"
            "v     24.9 m/s  56 mph");
  c.mode = 1;
  c.vsl_valid = false;
  c.v_vsl_mps = NAN;
  c.v_pr_valid = false;
  EXPECT_EQ(DriveScene::panelText(c).substr(0, 33), "Normal\nv_vsl --\nv_pr  --\nv_des 25");
  scene_.setController(c);
  const auto panel = scene_.panelMarker();
  ASSERT_TRUE(panel);
  EXPECT_EQ(panel->frame_id, "base_link");
  EXPECT_EQ(panel->color, modeColor(1));
  EXPECT_EQ(modeName(4), "CBF");
  EXPECT_EQ(modeName(9), "mode 9");
}

TEST_F(DriveSceneTest, FullSceneHasEveryPart) {
  EXPECT_EQ(scene_.markers().size(), 1u);  // only the ego car before any input
  const Gantry* g21 = scene_.gantryTable().find(21);
  scene_.setPose({1.0, g21->map_m, 0.0});
  scene_.setRadar(radar());
  ControllerInput c;
  scene_.setController(c);
  const auto ms = scene_.markers();
  EXPECT_EQ(countNs(ms, "road"), 1);
  EXPECT_EQ(countNs(ms, "ego"), 1);
  EXPECT_EQ(countNs(ms, "panel"), 1);
  EXPECT_EQ(countNs(ms, "tracks"), 3);
  EXPECT_GE(countNs(ms, "gantries"), 3);  // no direction known yet: both carriageways
  const MarkerSpec* road = findMarker(ms, "road", 0);
  EXPECT_EQ(road->shape, MarkerShape::kTriangleList);
  ASSERT_GE(road->points_m.size(), 300u);  // ~100 segments of 16 m within 800 m, 2 triangles each
  EXPECT_EQ(road->points_m.size() % 6, 0u);
  // The ribbon is road_width_m wide: the two edge points of a segment start are 16 m apart.
  EXPECT_NEAR((road->points_m[0] - road->points_m[1]).norm(), 16.0, 1e-9);
}

// The paper's rule by hand, with a 1 mph tolerance written here (not read from the code).
TEST(PaperRule, EgoSpeedAgainstThePostedLimit) {
  const double limit_mps = 55 * 0.44704, tol_mps = 0.44704;
  EXPECT_EQ(paperMode(limit_mps - 2.0, limit_mps, true, tol_mps), PaperMode::kCbf);
  EXPECT_EQ(paperMode(limit_mps - 0.4, limit_mps, true, tol_mps), PaperMode::kVsl);
  EXPECT_EQ(paperMode(limit_mps, limit_mps, true, tol_mps), PaperMode::kVsl);
  EXPECT_EQ(paperMode(limit_mps + 0.4, limit_mps, true, tol_mps), PaperMode::kVsl);
  EXPECT_EQ(paperMode(limit_mps + 0.5, limit_mps, true, tol_mps), PaperMode::kMiddleway);
  EXPECT_EQ(paperMode(limit_mps, limit_mps, false, tol_mps), PaperMode::kNone);
  EXPECT_EQ(paperMode(NAN, limit_mps, true, tol_mps), PaperMode::kNone);
  EXPECT_STREQ(paperModeName(PaperMode::kMiddleway), "Middleway-Mode");
}

// The paper's figures: CBF red, VSL green, Middleway purple (dominant channel by hand).
TEST(Palette, ModesInThePapersColours) {
  const Rgba cbf = modeColor(4), vsl = modeColor(2), mw = modeColor(3);
  EXPECT_GT(cbf.r, 0.8f);
  EXPECT_LT(cbf.g, 0.2f);
  EXPECT_LT(cbf.b, 0.2f);
  EXPECT_GT(vsl.g, 0.6f);
  EXPECT_LT(vsl.r, 0.2f);
  EXPECT_LT(vsl.b, 0.3f);
  EXPECT_GT(mw.r, 0.4f);
  EXPECT_GT(mw.b, 0.6f);
  EXPECT_LT(mw.g, 0.3f);
  EXPECT_EQ(paperModeColor(PaperMode::kCbf), cbf);
  EXPECT_EQ(paperModeColor(PaperMode::kVsl), vsl);
  EXPECT_EQ(paperModeColor(PaperMode::kMiddleway), mw);
}

TEST_F(DriveSceneTest, PanelShowsThePapersRuleAndHoldBack) {
  ControllerInput c;
  c.mode = 4;  // the barrier binds...
  c.engaged = true;
  c.v_ego_mps = 26.8224 + 1.0;  // ...while the car is 1 m/s above the 60 mph limit
  c.v_vsl_mps = 26.8224;
  c.vsl_valid = true;
  c.v_des_mps = 27.0;
  c.hold_back = true;
  c.hold_back_reason = "lead data stale (0.8 s)";
  const std::string text = DriveScene::panelText(c, 0.44704);
  EXPECT_EQ(text.substr(0, 31), "CBF\npaper rule: Middleway-Mode\n");
  EXPECT_NE(text.find("\nHOLD BACK: lead data stale (0.8 s)"), std::string::npos);
  // without the tolerance the rule is left out
  EXPECT_EQ(DriveScene::panelText(c).substr(0, 10), "CBF\nv_vsl ");
}

TEST_F(DriveSceneTest, ForwardCollisionWarningCannotBeMissed) {
  ControllerInput c;
  c.engaged = true;
  scene_.setController(c);
  EXPECT_TRUE(scene_.warningMarkers().empty());
  EXPECT_EQ(countNs(scene_.markers(), "fcw"), 0);
  c.fcw = true;
  c.fcw_reason = "barrier asks -6.2 m/s2, the car can -3.5";
  scene_.setController(c);
  const auto ms = scene_.markers();
  const MarkerSpec* text = findMarker(ms, "fcw", 0);
  const MarkerSpec* wall = findMarker(ms, "fcw", 1);
  ASSERT_NE(text, nullptr);
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(text->text, "BRAKE! TAKE OVER\nbarrier asks -6.2 m/s2, the car can -3.5");
  EXPECT_EQ(text->color, colors::kFcw);
  // larger than any other text of the scene (the panel's 1.5 m, the gantries' 3 m)
  EXPECT_GE(text->scale_m.z(), 4.0);
  // the wall ahead of the car's front (rear axle + 3.6 m), across the whole road
  EXPECT_EQ(wall->frame_id, "base_link");
  EXPECT_GT(wall->position_m.x(), 3.6);
  EXPECT_GE(wall->scale_m.y(), scene_.config().road_width_m);
  c.hold_back = true;
  scene_.setController(c);
  EXPECT_EQ(countNs(scene_.warningMarkers(), "hold_back"), 1);
}

TEST(DriveMarkersConfig, RefusesNonFiniteAndOutOfRange) {
  EXPECT_TRUE(DriveMarkersConfig{}.validate().ok());
  const double kNan = std::numeric_limits<double>::quiet_NaN(), kInf = std::numeric_limits<double>::infinity();
  for (double bad : {kNan, kInf, -kInf, -1.0, 0.0, 1e9}) {
    DriveMarkersConfig c;
    c.rate_hz = bad;
    const auto check = c.validate();
    EXPECT_FALSE(check.ok()) << bad;
    EXPECT_NE(check.message().find("rate_hz"), std::string::npos);
    DriveMarkersConfig g;
    g.scene.gantry_radius_m = bad;
    EXPECT_FALSE(g.validate().ok()) << bad;
  }
  DriveMarkersConfig lat;
  lat.origin_latitude_deg = 91.0;
  EXPECT_NE(lat.validate().message().find("origin_latitude_deg"), std::string::npos);
  DriveMarkersConfig frame;
  frame.scene.map_frame = "";
  EXPECT_FALSE(frame.validate().ok());
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
