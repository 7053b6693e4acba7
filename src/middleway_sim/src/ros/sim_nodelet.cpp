// middleway_sim/SimNodelet: the ROS-free Simulation in lockstep with the stack, on /clock.
//
// Loaded into the car's nodelet manager (launch/sim.launch), so that /clock, the virtual bus
// and the stack's outputs pass in process (zero-copy) and the simulator sees the stack's own
// clock. Each 10 ms step:
//   1. /clock := the step's time; wait until this process's ROS time has it.
//   2. Wait for every tick of the stack's timers due by then (the ACC_CONTROL sender's frame
//      on /car/can/tx, gps2vsl's /vsl/state; lockstep.h), so a tick sees the state after the
//      previous step; the ACC_CONTROL frames received are applied to the car.
//   3. The radar's frames (bus 1), then the powertrain's (bus 0) and the GPS fix, in order;
//      after each frame that makes the receiver publish, what follows from it is waited for
//      (the estimator's /middleway/prevailing_speed for TRACK_B_15, the controller's
//      /middleway/state for SPEED, /car/cruise and /car/lead for PCM_CRUISE and DSU_CRUISE;
//      publishFrames). The car's manager runs one worker thread in the simulator
//      (launch/sim.launch), so the nodelets' callbacks run in the order of their inputs.
// gps2vsl's feed fetches are in the lockstep too: with its `lockstep` parameter (sim.launch)
// each fetch starts on a gps2vsl tick, asks the feed server for that tick's simulated time and
// is applied before the tick's /vsl/state, which step 2 waits for.
// Nothing in the loop waits on wall time but the optional pace (~time_factor, 0: as fast as
// the stack allows) and a per-step guard (~step_timeout_s) that reports a stack that stopped
// answering. The results then do not depend on the machine's speed or load.
//
// Publishes  /clock, /sim/can/frames (can_to_ros/CanFrame; corrupted SPEED frames too during
//            bus_errors), /gps/fix (nothing during GPS loss),
//            /sim/truth (middleway_sim/SimTruth)
// Subscribes /car/can/tx (ACC_CONTROL), /middleway/state, /middleway/prevailing_speed, /vsl/state
// Parameters (private): SimNodeConfig (sim_node_config.h); at the end ~summary (JSON) is
// written and, with ~shutdown_at_end, the process (and with it the launch) ends.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/NavSatFix.h>

#include <can_to_ros/CanFrame.h>
#include <can_to_ros/CruiseState.h>
#include <can_to_ros/LeadVehicle.h>
#include <can_to_ros/dbc/codec.h>
#include <can_to_ros/ros/ros_conversions.h>
#include <gps2vsl/VslState.h>
#include <gps2vsl/core/feed_client.hpp>
#include <middleway_controller/MiddlewayState.h>
#include <middleway_controller/PrevailingSpeed.h>
#include <middleway_controller/SpeedSetpoint.h>
#include <middleway_common/ros_params.h>
#include <middleway_sim/SimTruth.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <sstream>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <pthread.h>

#include "middleway_sim/core/drive_summary.h"
#include "middleway_sim/core/lockstep.h"
#include "middleway_sim/core/sim_node_config.h"

namespace middleway_sim {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kStampToleranceNs = 1000;

struct StateSample {
  ControllerSample c;  // the fields the summary reads
  std::string mode_name;
};

}  // namespace

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override {
    stop_ = true;
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    closeBag();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    middleway::ParamReader p(pnh);
    SimNodeConfig& c = cfg_;
    p.get("rds", c.rds);
    p.get("leader", c.leader);
    p.get("mm_locations", c.mm_locations);
    p.get("gantries", c.gantries);
    p.get("schedule", c.schedule);
    p.get("driver", c.driver);
    p.get("events", c.events);
    p.get("summary", c.summary);
    p.get("bag", bag_path_);
    p.get("bag_topics", bag_topics_);
    p.get("feed_control_url", c.feed_control_url);
    p.get("duration_s", c.duration_s);
    p.get("time_factor", c.time_factor);
    p.get("truth_rate_hz", c.truth_rate_hz);
    p.get("progress_period_s", c.progress_period_s);
    p.get("wait_for_stack_s", c.wait_for_stack_s);
    p.get("step_timeout_s", c.step_timeout_s);
    p.get("wait_for_controller", c.wait_for_controller);
    p.get("shutdown_at_end", c.shutdown_at_end);
    p.get("seed", c.seed);
    p.get("start_mm", c.sim.start_mm);
    p.get("end_mm", c.sim.end_mm);
    p.get("ego_lane", c.sim.ego_lane);
    p.get("initial_speed_mps", c.sim.initial_speed_mps);
    p.get("start_offset_s", c.sim.field_t0_s);
    p.get("gps_noise_m", c.sim.gps_noise_m);
    p.get("traffic", c.sim.traffic);
    p.get("leader_gap_m", c.sim.traffic_params.scripted_leader_gap_m);
    p.get("radar_dropout_probability", c.sim.radar.dropout_probability);
    p.get("radar_long_noise_m", c.sim.radar.long_noise_m);
    p.get("radar_speed_noise_mps", c.sim.radar.speed_noise_mps);
    // The tick rates are the stack's own parameters (one definition: its launch file).
    std::string sender_node = "/accel_command_sender", vsl_node = "/gps2vsl";
    p.get("sender_node", sender_node);
    p.get("vsl_node", vsl_node);
    // Not set: the node runs at its own default, which sim_node_config.h takes from its struct.
    ros::param::get(sender_node + "/rate_hz", c.sender_rate_hz);
    ros::param::get(vsl_node + "/publish_rate_hz", c.vsl_rate_hz);
    bool vsl_lockstep = false;
    ros::param::get(vsl_node + "/lockstep", vsl_lockstep);
    if (!vsl_lockstep)
      NODELET_WARN("middleway_sim: %s/lockstep is not true: gps2vsl's feed fetches run on wall time, and a changed "
                   "limit may arrive a cycle earlier or later from run to run", vsl_node.c_str());
    p.warnUnknown();
    if (!middleway::acceptOrFailStart(getName(), p, validate(c))) return;
    try {
      world_ = load_world(c);
      sender_ticks_ = std::make_unique<TimerTicks>(timer_period_ns(c.sender_rate_hz));
      vsl_ticks_ = std::make_unique<TimerTicks>(timer_period_ns(c.vsl_rate_hz));
    } catch (const std::exception& e) {
      return middleway::failStart(std::string("middleway_sim: ") + e.what());
    }
    clock0_ = ros::Time(world_.clock0_s);
    if (!c.summary.empty()) std::remove(c.summary.c_str());  // a stale one must not pass for this drive
    for (const auto& e : parse_events(c.events))
      if (e.name == "feed_outage" && c.feed_control_url.empty())
        NODELET_WARN("middleway_sim: feed_outage event without ~feed_control_url: the feed is not faulted");

    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    frames_pub_ = nh.advertise<can_to_ros::CanFrame>("/sim/can/frames", 2000);
    gps_pub_ = nh.advertise<sensor_msgs::NavSatFix>("/gps/fix", 20);
    truth_pub_ = nh.advertise<middleway_sim::SimTruth>("/sim/truth", 50);
    const auto hints = ros::TransportHints().tcpNoDelay();
    tx_sub_ = nh.subscribe("/car/can/tx", 200, &SimNodelet::onTx, this, hints);
    state_sub_ = nh.subscribe("/middleway/state", 200, &SimNodelet::onState, this, hints);
    pr_sub_ = nh.subscribe("/middleway/prevailing_speed", 200, &SimNodelet::onPrevailing, this, hints);
    vsl_sub_ = nh.subscribe("/vsl/state", 200, &SimNodelet::onVsl, this, hints);
    cruise_sub_ = nh.subscribe("/car/cruise", 200, &SimNodelet::onCruise, this, hints);
    lead_sub_ = nh.subscribe("/car/lead", 200, &SimNodelet::onLead, this, hints);
    if (!bag_path_.empty() && !startRecorder()) return;
    thread_ = std::thread([this] { run(); });
  }

  // ---- the bag, recorded in process (rosbag record in another process lost /middleway/state
  // messages at full speed: the controller's publisher queue holds 10). Each message is stamped
  // with the ROS time it arrived at, which in lockstep is the step's time.
  bool startRecorder() {
    try {
      bag_.open(bag_path_ + ".active", rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      middleway::failStart("middleway_sim: cannot write the bag " + bag_path_ + ": " + e.what());
      return false;
    }
    std::istringstream topics(bag_topics_);
    std::string topic;
    ros::NodeHandle& nh = getNodeHandle();
    while (topics >> topic) {
      bag_subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
          topic, 100000, boost::bind(&SimNodelet::onRecord, this, topic, boost::placeholders::_1)));
    }
    writer_ = std::thread([this] { writeBag(); });
    return true;
  }
  void onRecord(const std::string& topic, const topic_tools::ShapeShifter::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(bag_mutex_);
    bag_queue_.push_back({topic, ros::Time::now(), m});
    bag_cv_.notify_one();
  }
  void writeBag() {
    // The simulator's data logger (rosbag record's part on the car): budget counts it apart.
    pthread_setname_np(pthread_self(), "middleway_sim");
    std::unique_lock<std::mutex> lock(bag_mutex_);
    while (true) {
      bag_cv_.wait(lock, [this] { return !bag_queue_.empty() || bag_closing_; });
      while (!bag_queue_.empty()) {
        BagItem item = std::move(bag_queue_.front());
        bag_queue_.pop_front();
        lock.unlock();
        try {
          bag_.write(item.topic, item.t.isZero() ? ros::TIME_MIN : item.t, *item.msg);
        } catch (const std::exception& e) {
          if (bag_errors_++ == 0) NODELET_ERROR("middleway_sim: writing the bag failed: %s", e.what());
        }
        lock.lock();
      }
      if (bag_closing_) return;
    }
  }
  // Every message received so far goes into the bag, then it gets its final name.
  void closeBag() {
    if (!writer_.joinable()) return;
    for (auto& sub : bag_subs_) sub.shutdown();
    {
      std::lock_guard<std::mutex> lock(bag_mutex_);
      bag_closing_ = true;
    }
    bag_cv_.notify_one();
    writer_.join();
    bag_.close();
    if (std::rename((bag_path_ + ".active").c_str(), bag_path_.c_str()) != 0)
      NODELET_ERROR("middleway_sim: cannot rename %s.active", bag_path_.c_str());
  }

  // ---- inputs from the stack (the nodelet's callback queue) ----
  void onTx(const can_to_ros::CanFrame::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    tx_frames_.push_back(can_to_ros::fromMsg(*m));
    ++tx_count_;
    cv_.notify_all();
  }
  void onState(const middleway_controller::MiddlewayState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t ns = (m->header.stamp - clock0_).toNSec();
    StateSample st;
    st.c.t_s = ns * 1e-9;
    st.c.engaged = m->engaged;
    st.c.mode = m->mode;
    st.c.v_ego_mps = m->v_ego_mps;
    st.c.v_pr_valid = m->v_pr_valid;
    st.c.v_pr_mps = m->v_pr_mps;
    st.c.vsl_valid = m->vsl_valid;
    st.c.v_vsl_mps = m->v_vsl_mps;
    st.c.hold_back = m->hold_back;
    st.mode_name = m->mode_name;
    states_.push_back(std::move(st));
    last_state_ns_ = std::max(last_state_ns_, ns);
    ++state_count_;
    cv_.notify_all();
  }
  void onPrevailing(const middleway_controller::PrevailingSpeed::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++pr_count_;
    cv_.notify_all();
  }
  void onCruise(const can_to_ros::CruiseState::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++cruise_count_;
    cv_.notify_all();
  }
  void onLead(const can_to_ros::LeadVehicle::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++lead_count_;
    cv_.notify_all();
  }
  void onVsl(const gps2vsl::VslState::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++vsl_count_;
    cv_.notify_all();
  }

  // Waits (wall time only as a guard) until ready() holds under the lock; false on a timeout.
  // Where the loop's wall time goes (the profile printed at the end of the drive).
  enum Slot { kPhysics, kOwnClock, kTicks, kEstimator, kController, kCruise, kLead, kSlots };
  struct Timed {
    Timed(double* acc) : acc_(acc), t0_(Clock::now()) {}
    ~Timed() { *acc_ += std::chrono::duration<double>(Clock::now() - t0_).count(); }
    double* acc_;
    Clock::time_point t0_;
  };

  template <typename Pred>
  bool waitFor(Pred ready, const char* what, Slot slot) {
    Timed timed(&profile_s_[slot]);
    std::unique_lock<std::mutex> lock(mutex_);
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.step_timeout_s));
    while (!ready()) {
      if (stop_ || !ros::ok()) return false;
      if (cv_.wait_until(lock, std::min<Clock::time_point>(deadline, Clock::now() + std::chrono::milliseconds(100))) ==
              std::cv_status::timeout &&
          Clock::now() >= deadline) {
        ++lockstep_breaks_;
        if (lockstep_breaks_ <= 5)
          NODELET_ERROR("middleway_sim: lockstep broken at t=%.2f s: no %s within %.1f s (results may now depend on "
                        "the machine's speed)",
                        world_.sim->t_s(), what, cfg_.step_timeout_s);
        return false;
      }
    }
    return true;
  }

  void publishClock(int64_t ns) {
    auto c = boost::make_shared<rosgraph_msgs::Clock>();
    c->clock = clock0_ + ros::Duration().fromNSec(ns);
    clock_pub_.publish(c);
  }
  ros::Time stamp(double t_s) const { return clock0_ + ros::Duration().fromNSec(offset_ns(t_s)); }

  // This process's ROS time reaches the step's /clock (its own subscription, on the global queue).
  bool waitForOwnClock(int64_t ns) {
    Timed timed(&profile_s_[kOwnClock]);
    const ros::Time target = clock0_ + ros::Duration().fromNSec(ns);
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.step_timeout_s));
    while (ros::Time::now() < target) {
      if (stop_ || !ros::ok()) return false;
      if (Clock::now() >= deadline) {
        ++lockstep_breaks_;
        NODELET_ERROR("middleway_sim: this process's ROS time did not reach the published /clock");
        return false;
      }
      std::this_thread::yield();
    }
    return true;
  }

  bool waitForStack() {
    // The stack must be up before the drive starts: the receiver reading the bus, the sender,
    // gps2vsl, the estimator, the selector and the controller connected. No /clock until then:
    // every timer of the stack is created at ROS time 0, and the first /clock (clock0) gives
    // each the same phase, with every reader of its output already subscribed (lockstep.h).
    const auto t0 = Clock::now();
    ros::Subscriber setpoint = getNodeHandle().subscribe("/middleway/speed_setpoint", 1, &SimNodelet::onAny, this);
    while (!stop_ && ros::ok()) {
      const bool up = frames_pub_.getNumSubscribers() > 0 && tx_sub_.getNumPublishers() > 0 &&
                      vsl_sub_.getNumPublishers() > 0 && cruise_sub_.getNumPublishers() > 0 &&
                      lead_sub_.getNumPublishers() > 0 &&
                      (!cfg_.wait_for_controller ||
                       (state_sub_.getNumPublishers() > 0 && pr_sub_.getNumPublishers() > 0 &&
                        setpoint.getNumPublishers() > 0));
      if (up) break;
      const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
      if (waited > cfg_.wait_for_stack_s) {
        NODELET_FATAL("middleway_sim: after %.0f s the stack is not up: /sim/can/frames readers %u, publishers of "
                      "/car/can/tx %u, /car/cruise %u, /car/lead %u, /vsl/state %u, /middleway/prevailing_speed %u, "
                      "/middleway/speed_setpoint %u, /middleway/state %u",
                      waited, frames_pub_.getNumSubscribers(), tx_sub_.getNumPublishers(),
                      cruise_sub_.getNumPublishers(), lead_sub_.getNumPublishers(), vsl_sub_.getNumPublishers(),
                      pr_sub_.getNumPublishers(), setpoint.getNumPublishers(), state_sub_.getNumPublishers());
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    setpoint.shutdown();
    // A nodelet advertises before it subscribes in onInit: let the last one finish.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    // clock0: the timers' ticks at clock0 and gps2vsl's first feed fetch settle, then the
    // counts start from here.
    uint64_t last = ~0ULL;
    for (int quiet = 0; quiet < 5 && !stop_ && ros::ok();) {
      publishClock(0);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      std::lock_guard<std::mutex> lock(mutex_);
      const uint64_t n = tx_count_ + vsl_count_ + state_count_ + pr_count_ + cruise_count_ + lead_count_;
      quiet = n == last ? quiet + 1 : 0;
      last = n;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    tx_base_ = tx_count_;
    vsl_base_ = vsl_count_;
    tx_frames_.clear();
    states_.clear();  // the controller's watchdog states while nothing moved
    return !stop_ && ros::ok();
  }
  void onAny(const middleway_controller::SpeedSetpoint::ConstPtr&) {}

  void feedFault(const char* fault) {
    gps2vsl::FeedClientConfig fc;
    fc.url = cfg_.feed_control_url + "?fault=" + fault;
    fc.total_timeout_s = 2.0;
    const gps2vsl::FetchResult r = gps2vsl::FeedClient::fetch_once(fc);
    if (!r.ok) NODELET_WARN("middleway_sim: feed fault request %s failed: %s", fc.url.c_str(), r.error.c_str());
    else NODELET_INFO("middleway_sim: feed fault -> %s", fault);
  }

  // Publishes the step's frames in order. After each frame that makes the receiver publish
  // (dbc/topics.yaml's publish_on), waits for what follows from it before the next frame: the
  // receiver publishes by value, and roscpp hands such messages to their readers from its poll
  // thread, publication by publication, so two triggers in flight at once could reach the
  // selector in either order. Frames that trigger nothing only change what a later trigger
  // publishes (the receiver handles frames in order on one thread).
  //   TRACK_B_15 -> /car/radar/tracks -> the estimator's /middleway/prevailing_speed
  //   SPEED      -> /car/state -> selector -> the controller's /middleway/state
  //   PCM_CRUISE -> /car/cruise, DSU_CRUISE -> /car/lead (the simulator's own copy)
  void publishFrames(const std::vector<can_to_ros::Frame>& frames, uint8_t bus) {
    namespace dbc = can_to_ros::dbc;
    for (const auto& f : frames) {
      if (f.bus != bus) continue;
      auto m = boost::make_shared<can_to_ros::CanFrame>(can_to_ros::toMsg(f));
      m->header.stamp = stamp(f.stamp_s);
      frames_pub_.publish(m);
      if (f.is_extended) continue;
      if (f.id == dbc::TrackB15::kId && cfg_.wait_for_controller) {
        const uint64_t want = ++pr_expected_;
        if (!waitFor([&] { return pr_count_ >= want; }, "/middleway/prevailing_speed of the radar cycle", kEstimator)) resync();
      } else if (f.id == dbc::Speed::kId && cfg_.wait_for_controller) {
        // The stack passes stamps through double seconds (about 0.24 us at this epoch).
        const int64_t want = offset_ns(f.stamp_s) - kStampToleranceNs;
        if (!waitFor([&] { return last_state_ns_ >= want; }, "/middleway/state of the SPEED frame", kController)) resync();
      } else if (f.id == dbc::PcmCruise::kId) {
        const uint64_t want = ++cruise_expected_;
        if (!waitFor([&] { return cruise_count_ >= want; }, "/car/cruise of PCM_CRUISE", kCruise)) resync();
      } else if (f.id == dbc::DsuCruise::kId) {
        const uint64_t want = ++lead_expected_;
        if (!waitFor([&] { return lead_count_ >= want; }, "/car/lead of DSU_CRUISE", kLead)) resync();
      }
    }
  }
  // After a broken wait: count from what has arrived.
  void resync() {
    std::lock_guard<std::mutex> lock(mutex_);
    pr_expected_ = pr_count_;
    cruise_expected_ = cruise_count_;
    lead_expected_ = lead_count_;
  }

  void run() {
    pthread_setname_np(pthread_self(), "middleway_sim");  // budget: the simulator's CPU apart from the stack's
    if (!waitForStack()) {
      NODELET_ERROR("middleway_sim: drive failed (the stack did not come up)");  // `drive` waits for this line
      if (cfg_.shutdown_at_end) ros::requestShutdown();
      return;
    }
    Simulation& sim = *world_.sim;
    const double dt = cfg_.sim.dt_s;
    const auto wall0 = Clock::now();
    double next_truth = 0.0, next_progress = cfg_.progress_period_s;
    bool feed_faulted = false, was_collision = false;
    resync();
    std::vector<can_to_ros::Frame> tx;
    std::vector<StateSample> states;
    while (!stop_ && ros::ok()) {
      if (cfg_.duration_s > 0 && sim.t_s() >= cfg_.duration_s) { end_reason_ = "duration"; break; }
      if (sim.finished()) { end_reason_ = "end of the road"; break; }
      if (cfg_.time_factor > 0) {  // pace only: no result depends on it
        const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
        if (sim.t_s() > wall * cfg_.time_factor)
          std::this_thread::sleep_for(std::chrono::duration<double>(sim.t_s() / cfg_.time_factor - wall));
      }
      if (!cfg_.feed_control_url.empty()) {
        const bool outage = sim.event_active("feed_outage");
        if (outage != feed_faulted) { feedFault(outage ? "http500" : "none"); feed_faulted = outage; }
      }
      StepOutput out;
      {
        Timed timed(&profile_s_[kPhysics]);
        out = sim.step();
      }
      const int64_t ns = offset_ns(sim.t_s());

      // 1-2: the clock, then every tick due by it.
      publishClock(ns);
      waitForOwnClock(ns);
      const uint64_t tx_due = sender_ticks_->due_by(ns), vsl_due = vsl_ticks_->due_by(ns);
      if (!waitFor([&] { return tx_count_ - tx_base_ >= tx_due && vsl_count_ - vsl_base_ >= vsl_due; },
                   "tick of the ACC_CONTROL sender or gps2vsl", kTicks)) {
        std::lock_guard<std::mutex> lock(mutex_);  // resynchronise the counts after a break
        if (tx_count_ - tx_base_ < tx_due) tx_base_ = tx_count_ >= tx_due ? tx_count_ - tx_due : 0;
        if (vsl_count_ - vsl_base_ < vsl_due) vsl_base_ = vsl_count_ >= vsl_due ? vsl_count_ - vsl_due : 0;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        tx.swap(tx_frames_);
      }
      for (const auto& f : tx)
        if (!sim.on_can_frame(f) && bad_logged_++ < 5) NODELET_WARN("middleway_sim: undecodable ACC_CONTROL frame");
      tx.clear();

      // 3-4: the radar cycle, then the powertrain and GPS, each trigger answered in turn.
      publishFrames(out.frames, 1);
      publishFrames(out.frames, 0);
      for (const auto& f : out.bus_error_frames) {  // bus_errors: nothing answers them, nothing to wait for
        auto m = boost::make_shared<can_to_ros::CanFrame>(can_to_ros::toMsg(f));
        m->header.stamp = stamp(f.stamp_s);
        frames_pub_.publish(m);
      }
      if (out.gps && out.gps->valid) publishFix(*out.gps);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        states.swap(states_);
      }
      for (const auto& s : states) {
        summary_.add_controller(s.c);
        last_mode_ = s.mode_name;
        ++states_seen_;
      }
      states.clear();

      const Truth& tr = out.truth;
      summary_.add_truth(tr.t_s, dt, tr.cruise_engaged, tr.ego_speed_mps, tr.ego_accel_mps2, tr.lead_present,
                         tr.gap_m, tr.collision && !was_collision, tr.posted_limit_mph);
      if (tr.collision && !was_collision)
        NODELET_ERROR("middleway_sim: COLLISION at t=%.2f s, mm %.3f, ego %.1f m/s, lead %.1f m/s", tr.t_s,
                      tr.ego_mile_marker, tr.ego_speed_mps, tr.lead_speed_mps);
      was_collision = tr.collision;
      if (tr.t_s >= next_truth - 1e-9) {
        next_truth += 1.0 / cfg_.truth_rate_hz;
        publishTruth(tr);
      }
      if (tr.t_s >= next_progress) {
        next_progress += cfg_.progress_period_s;
        const double w = std::chrono::duration<double>(Clock::now() - wall0).count();
        NODELET_INFO("middleway_sim: t=%6.0f s%s  MM %.2f  ego %4.1f m/s  gap %5.1f m  posted %s mph  mode %s  (%.1fx real time)",
                     tr.t_s, cfg_.duration_s > 0 ? ("/" + std::to_string(int(cfg_.duration_s))).c_str() : "",
                     tr.ego_mile_marker, tr.ego_speed_mps, std::isfinite(tr.gap_m) ? tr.gap_m : -1.0,
                     std::isfinite(tr.posted_limit_mph) ? std::to_string(int(tr.posted_limit_mph)).c_str() : "-",
                     last_mode_.empty() ? "-" : last_mode_.c_str(), tr.t_s / std::max(w, 1e-3));
      }
    }
    if (feed_faulted) feedFault("none");
    wall_s_ = std::chrono::duration<double>(Clock::now() - wall0).count();
    finish();
  }

  void publishFix(const GpsFix& g) {
    auto fix = boost::make_shared<sensor_msgs::NavSatFix>();
    fix->header.stamp = stamp(g.t_s);
    fix->header.frame_id = "gps";
    fix->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
    fix->status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
    fix->latitude = g.position.latitude_deg;
    fix->longitude = g.position.longitude_deg;
    fix->altitude = 180.0;
    const double var = std::max(1.0, cfg_.sim.gps_noise_m * cfg_.sim.gps_noise_m);
    fix->position_covariance = {var, 0, 0, 0, var, 0, 0, 0, 4 * var};
    fix->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
    gps_pub_.publish(fix);
  }

  void publishTruth(const Truth& tr) {
    auto m = boost::make_shared<middleway_sim::SimTruth>();
    m->header.stamp = stamp(tr.t_s);
    m->sim_time_s = tr.t_s;
    m->ego_position_m = tr.ego_position_m;
    m->ego_mile_marker = tr.ego_mile_marker;
    m->ego_speed_mps = tr.ego_speed_mps;
    m->ego_accel_mps2 = tr.ego_accel_mps2;
    m->accel_request_mps2 = tr.accel_request_mps2;
    m->cruise_engaged = tr.cruise_engaged;
    m->lead_present = tr.lead_present;
    m->lead_id = tr.lead_id;
    m->gap_m = tr.gap_m;
    m->lead_speed_mps = tr.lead_speed_mps;
    m->time_headway_s = tr.time_headway_s;
    m->collision = tr.collision;
    m->collisions = tr.collisions;
    m->posted_limit_mph = tr.posted_limit_mph;
    m->field_speed_mps = tr.field_speed_mps;
    m->events = tr.events;
    truth_pub_.publish(m);
  }

  void finish() {
    const Simulation& sim = *world_.sim;
    NODELET_INFO("middleway_sim: drive ended (%s) at t=%.1f s in %.1f s wall (%.1fx real time); %llu ACC_CONTROL "
                 "frames, %llu bad, %llu controller states; lockstep breaks %llu",
                 end_reason_.empty() ? "stopped" : end_reason_.c_str(), sim.t_s(), wall_s_,
                 sim.t_s() / std::max(wall_s_, 1e-3), (unsigned long long)sim.commands(),
                 (unsigned long long)sim.bad_commands(), (unsigned long long)states_seen_,
                 (unsigned long long)lockstep_breaks_);
    double waited = 0.0;
    for (int i = kOwnClock; i < kSlots; ++i) waited += profile_s_[i];
    NODELET_INFO("middleway_sim: profile of the %.1f s wall: simulation %.1f s; waiting for this process's clock "
                 "%.1f s, the stack's timer ticks %.1f s (sender 30 Hz, gps2vsl 10 Hz; roscpp looks at simulated "
                 "time every 1 ms), the estimator %.1f s, the selector+controller %.1f s, /car/cruise %.1f s, "
                 "/car/lead %.1f s; publishing, summary and the rest %.1f s",
                 wall_s_, profile_s_[kPhysics], profile_s_[kOwnClock], profile_s_[kTicks], profile_s_[kEstimator],
                 profile_s_[kController], profile_s_[kCruise], profile_s_[kLead],
                 wall_s_ - waited - profile_s_[kPhysics]);
    // The messages of the last step reach the recorder's queue (in process), then the bag closes.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    closeBag();
    bool summary_failed = false;
    if (!end_reason_.empty() && !cfg_.summary.empty()) {
      // Written to a temporary name and renamed: a reader never sees half a summary.
      const std::string tmp = cfg_.summary + ".tmp";
      std::ofstream out(tmp);
      out << summary_.to_json().dump(2) << "\n";
      out.close();
      if (!out || std::rename(tmp.c_str(), cfg_.summary.c_str()) != 0) {
        NODELET_FATAL("middleway_sim: cannot write %s", cfg_.summary.c_str());
        summary_failed = true;
      }
    }
    // The last line of a drive: the bag and the summary are closed. `drive` (which runs the
    // launch with shutdown_at_end false) waits for it, then stops the stack in order.
    if (end_reason_.empty() || summary_failed || bag_errors_ > 0)
      NODELET_ERROR("middleway_sim: drive failed (%s)", end_reason_.empty() ? "stopped before the end"
                                                        : summary_failed ? "no summary" : "bag write errors");
    else
      NODELET_INFO("middleway_sim: drive complete (%s)", end_reason_.c_str());
    if (cfg_.shutdown_at_end) {
      ros::requestShutdown();
    }
  }

  struct BagItem {
    std::string topic;
    ros::Time t;
    topic_tools::ShapeShifter::ConstPtr msg;
  };
  std::string bag_path_, bag_topics_;
  rosbag::Bag bag_;
  std::vector<ros::Subscriber> bag_subs_;
  std::thread writer_;
  std::mutex bag_mutex_;
  std::condition_variable bag_cv_;
  std::deque<BagItem> bag_queue_;
  bool bag_closing_ = false;
  uint64_t bag_errors_ = 0;

  SimNodeConfig cfg_;
  SimWorld world_;
  ros::Time clock0_;
  std::unique_ptr<TimerTicks> sender_ticks_, vsl_ticks_;
  ros::Publisher clock_pub_, frames_pub_, gps_pub_, truth_pub_;
  ros::Subscriber tx_sub_, state_sub_, pr_sub_, vsl_sub_, cruise_sub_, lead_sub_;
  std::thread thread_;
  std::atomic<bool> stop_{false};

  std::mutex mutex_;  // guards what the callbacks fill
  std::condition_variable cv_;
  std::vector<can_to_ros::Frame> tx_frames_;
  std::vector<StateSample> states_;
  uint64_t tx_count_ = 0, vsl_count_ = 0, state_count_ = 0, pr_count_ = 0, cruise_count_ = 0, lead_count_ = 0, tx_base_ = 0, vsl_base_ = 0;
  int64_t last_state_ns_ = -1;
  uint64_t pr_expected_ = 0, cruise_expected_ = 0, lead_expected_ = 0;  // the loop thread's

  // The paper rule's tolerance from the message: one definition of the number.
  DriveSummary summary_{middleway_controller::MiddlewayState::PAPER_RULE_TOLERANCE_MPS};
  std::string end_reason_, last_mode_;
  uint64_t states_seen_ = 0, lockstep_breaks_ = 0;
  int bad_logged_ = 0;
  double wall_s_ = 0.0;
  double profile_s_[kSlots] = {};
};

}  // namespace middleway_sim

PLUGINLIB_EXPORT_CLASS(middleway_sim::SimNodelet, nodelet::Nodelet)
