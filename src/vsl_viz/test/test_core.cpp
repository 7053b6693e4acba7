// Unit tests of the ROS-free core: map frame, heading, gantry table, marker content.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "vsl_viz/drive_scene.h"
#include "vsl_viz/gantry_table.h"
#include "vsl_viz/heading_estimator.h"
#include "vsl_viz/local_map_frame.h"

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

TEST(HeadingEstimator, HeadingFromSuccessiveFixes) {
  HeadingEstimator h;
  EXPECT_FALSE(h.update(0.0, {0.0, 0.0}));
  EXPECT_FALSE(h.update(0.1, {1.0, 0.0}));  // moved 1 m: below the 3 m baseline
  auto yaw = h.update(0.2, {3.5, 0.0});
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, 0.0, 1e-9);  // east
  yaw = h.update(0.4, {3.5, 10.0});
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, M_PI / 2, 1e-9);  // north
  // Standstill with GPS noise keeps the heading.
  yaw = h.update(0.5, {3.9, 9.7});
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, M_PI / 2, 1e-9);
  // South-west.
  yaw = h.update(1.0, {-6.5, 0.0});
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, std::atan2(-10.0, -10.0), 1e-9);
}

TEST(HeadingEstimator, TimeGoingBackwardsStartsOver) {
  HeadingEstimator h;
  h.update(10.0, {0.0, 0.0});
  ASSERT_TRUE(h.update(10.5, {10.0, 0.0}));
  EXPECT_FALSE(h.update(1.0, {0.0, 0.0}));  // bag played again
  // A gap longer than max_gap_s re-anchors without a heading across the gap...
  EXPECT_FALSE(h.update(20.0, {100.0, 100.0}));
  // ...and the next fix gives one.
  auto yaw = h.update(20.5, {100.0, 90.0});
  ASSERT_TRUE(yaw);
  EXPECT_NEAR(*yaw, -M_PI / 2, 1e-9);
}

TEST(GantryTable, ShippedTableHasTheCorridorsGantries) {
  LocalMapFrame frame;
  const auto table = GantryTable::load(kData + "/gantries.csv", frame);
  ASSERT_EQ(table.gantries().size(), 67u);
  int east = 0;
  for (const auto& g : table.gantries()) {
    east += g.direction == TravelDirection::kEast;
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
  EXPECT_EQ(g21->direction, TravelDirection::kEast);
  EXPECT_NEAR(g21->latitude_deg, 36.0007096, 1e-7);
  EXPECT_NEAR(g21->longitude_deg, -86.60511, 2e-4);
  EXPECT_EQ(table.find(999), nullptr);
}

TEST(GantryTable, NearFiltersByDirectionAndSortsByDistance) {
  LocalMapFrame frame;
  const auto table = GantryTable::load(kData + "/gantries.csv", frame);
  const Gantry* g21 = table.find(21);
  const auto east = table.near(g21->map_m + Eigen::Vector3d(100, 0, 0), 1500.0, TravelDirection::kEast);
  ASSERT_GE(east.size(), 2u);
  EXPECT_EQ(east.front()->vsl_id, 21);
  for (size_t i = 1; i < east.size(); ++i) {
    EXPECT_EQ(east[i]->direction, TravelDirection::kEast);
    EXPECT_LE((east[i - 1]->map_m - g21->map_m).norm() - 100.0, (east[i]->map_m - g21->map_m).norm() + 100.0);
  }
  const auto both = table.near(g21->map_m, 1500.0, TravelDirection::kUnknown);
  EXPECT_GT(both.size(), east.size());  // the westbound gantries across the median
  EXPECT_TRUE(table.near(Eigen::Vector3d(1e6, 0, 0), 1500.0, TravelDirection::kUnknown).empty());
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
  vsl.direction = TravelDirection::kEast;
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
    EXPECT_EQ(g->direction, TravelDirection::kEast);  // only the carriageway the car is on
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

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
