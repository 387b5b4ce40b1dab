#include "app/topology.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "app/scenario_contacts.hpp"
#include "app/scripted_ownship.hpp"
#include "dynamics/frames.hpp"
#include "net/dis/dis_component.hpp"
#include "net/dis/dis_contacts.hpp"
#include "net/dis/dis_weapons.hpp"
#include "net/dis/udp_transport.hpp"

#include "kernel/scenario_source.hpp"
#include "kernel/triggered_source.hpp"

namespace keel::app {

Topology::~Topology() {
  if (dis_transport_) dis_transport_->stop();  // I/O threads end before the parts they feed
}

std::unique_ptr<Topology> Topology::build(const RunConfig& cfg, const RunOptions& opt,
                                          config::FileBundle& files, config::Diagnostics& diag) {
  std::unique_ptr<Topology> t(new Topology());
  t->cfg_ = cfg;
  t->opt_ = opt;
  if (opt.mode == Mode::kLive) {
    t->clock_ = std::make_unique<kernel::MonotonicClock>();
  } else {
    t->clock_ = std::make_unique<kernel::SimClock>();
  }
  kernel::KernelConfig kc = cfg.kernel;
  kc.max_ticks = opt.max_ticks;
  kc.max_sim_time_ns = opt.max_sim_time_ns;
  // Replay ends with its log too: max_ticks 0 (a log with no tick) must not mean "forever".
  kc.stop_when_sources_exhausted = (opt.mode == Mode::kBatch && opt.max_ticks == 0) || opt.mode == Mode::kReplay;
  t->kernel_ = std::make_unique<kernel::Kernel>(kc, *t->clock_);

  constexpr double kDeg = std::numbers::pi / 180.0;
  const dynamics::NedOrigin origin(cfg.world.origin_lat_deg * kDeg, cfg.world.origin_lon_deg * kDeg);
  t->waves_ = dynamics::WaveField(cfg.sea);

  // Own ship: the scripted track when configured (tests), else the vehicle (dynamics).
  if (cfg.scripted_ownship.enabled) {
    t->components_.push_back(std::make_unique<ScriptedOwnShip>(cfg.scripted_ownship, origin, t->ownship_));
  }
  // DIS: a component always (decisions are part of the state, also in batch and replay);
  // sockets only in live runs.
  if (cfg.dis.enabled) {
    if (opt.mode == Mode::kLive) {
      std::string err;
      t->dis_transport_ = net::dis::UdpTransport::open(cfg.dis, err);
      if (t->dis_transport_) t->dis_transport_->watch_alarms(&t->io_alarms_);
      if (!t->dis_transport_) {
        diag.error("[dis]", 0, "address", err);
        return nullptr;
      }
      t->sources_.push_back(
          std::make_unique<net::dis::DisRxSource>(*t->dis_transport_, cfg.dis.max_pdus_per_tick));
    }
    auto dis = std::make_unique<net::dis::DisComponent>(cfg.dis, t->ownship_, origin, t->kernel_->rejections(),
                                                        t->dis_transport_.get());
    t->dis_ = dis.get();
    t->components_.push_back(std::move(dis));
  }

  // Sources, in drain order.
  if (opt.mode == Mode::kReplay) {
    t->replay_source_ = std::make_unique<kernel::ReplaySource>(*opt.replay);
    t->kernel_->add_source(t->replay_source_.get());
    t->verifier_ = std::make_unique<kernel::ReplayVerifier>(*opt.replay);
    t->kernel_->add_recorder(t->verifier_.get());
  }
  // Scenario (batch, or live on the real clock): its [[orders]], [[claims]] and [[faults]]
  // as inputs (logged and arbitrated like any input): station 0's as kOrder/kClaim, other
  // stations' as signed crew wire messages with heartbeats, exactly what a network panel
  // sends (kernel/crew/scenario_crew). A replay takes them from the input log instead.
  if (opt.mode != Mode::kReplay && opt.scenario) {
    kernel::crew::ScenarioCrew sc = opt.scenario->crew;
    // An event (periscope_mark, torpedo_fire, ...) acts on its rising edge, as a console's
    // button does: pressed in the order's tick, released by the same station one tick later,
    // so the next order of the same event acts again (it did not: the field stayed at 1).
    const double tick_s = 1.0 / cfg.kernel.rate_hz;
    for (const auto& o : opt.scenario->orders) {
      kernel::crew::ScenarioCrewOrder co = o.crew;
      co.t_s = o.t_s;
      co.line = o.line;
      for (const auto& [f, v] : o.fields) co.fields.push_back({f, v});
      kernel::crew::ScenarioCrewOrder release = co;
      release.fields.clear();
      release.tamper = kernel::crew::Tamper::kNone;
      release.replay_at_s.clear();
      release.t_s = o.t_s + tick_s;
      for (const auto& [f, v] : o.fields) {
        if (kernel::kFields[static_cast<size_t>(f)].kind == kernel::FieldKind::kEvent) release.fields.push_back({f, 0.0});
      }
      sc.orders.push_back(std::move(co));
      if (!release.fields.empty() && release.t_s <= opt.scenario->duration_s) sc.orders.push_back(std::move(release));
    }
    std::vector<kernel::crew::TimedInput> timed;
    std::string err;
    if (!kernel::crew::build_crew_inputs(sc, cfg.crew, opt.scenario->duration_s, opt.scenario->file, timed, err)) {
      diag.error(opt.scenario->file, 0, "", err);
      return nullptr;
    }
    std::vector<kernel::ScenarioSource::Entry> entries;
    entries.reserve(timed.size());
    for (auto& ti : timed) entries.push_back({ti.at_ns, ti.kind, std::move(ti.bytes)});
    t->sources_.push_back(std::make_unique<kernel::ScenarioSource>(std::move(entries)));
    // Triggered orders (`when`): station 0's kOrder inputs, pushed when own-ship state
    // reaches each condition (kernel/triggered_source.hpp).
    static_assert(static_cast<int>(kernel::Trigger::kAfterS) == static_cast<int>(config::TriggerKind::kAfterS) &&
                  static_cast<int>(kernel::Trigger::kHeadingChangeDeg) ==
                      static_cast<int>(config::TriggerKind::kHeadingChangeDeg));
    if (!opt.scenario->triggered.empty()) {
      std::vector<kernel::TriggeredSource::Entry> chain;
      for (const auto& tr : opt.scenario->triggered) {
        kernel::TriggeredSource::Entry e;
        e.when = static_cast<kernel::Trigger>(tr.order.when);
        e.value = tr.order.when_value;
        e.after_timed = tr.after_timed;
        e.armed_at_ns = static_cast<int64_t>(std::llround(tr.armed_at_s * 1e9));
        e.bytes = config::encode_scenario_order(tr.order);
        // Its events (a button) released one tick after it fires, as for timed orders above.
        config::ScenarioOrder release;
        for (const auto& [f, v] : tr.order.fields) {
          if (kernel::kFields[static_cast<size_t>(f)].kind == kernel::FieldKind::kEvent) release.fields.push_back({f, 0.0});
        }
        if (!release.fields.empty()) e.release = config::encode_scenario_order(release);
        chain.push_back(std::move(e));
      }
      t->sources_.push_back(std::make_unique<kernel::TriggeredSource>(std::move(chain), t->ownship_));
    }
  }
  // Scenario contacts: Keel simulates them and puts them on the exercise as Entity State
  // PDUs (batch and live alike); a replay takes those PDUs from the input log.
  if (opt.mode != Mode::kReplay && opt.scenario && !opt.scenario->contacts.empty()) {
    if (t->dis_ == nullptr) {
      diag.error(opt.scenario->file, opt.scenario->contacts.front().line, "contacts",
                 "scenario contacts enter as DIS Entity State PDUs: [dis] enabled must be true");
      return nullptr;
    }
    auto sc = std::make_unique<ScenarioContacts>(opt.scenario->contacts, cfg.dis, origin);
    t->scenario_contacts_ = sc.get();
    t->sources_.push_back(std::move(sc));
  }
  for (auto& s : t->sources_) t->kernel_->add_source(s.get());

  // Crew first: its arbitrate phase settles every control position before the vehicle
  // actuates; transports that decode crew messages (CAN) hand them over via crew().submit.
  t->crew_ = std::make_unique<kernel::crew::Arbiter>(cfg.crew, t->controls_, t->ownship_,
                                                     t->kernel_->rejections());
  // Order ranges from the vehicle (issue 14): rpm to +-MAX_RPM, each surface to its limit,
  // for every source alike (scenario, CAN, DDS, autohelm): beyond them the field's rule
  // applies and the order is counted (rpm refused: crew.out_of_range; surfaces clamped:
  // crew.clamped).
  if (cfg.vehicle.loaded && !cfg.scripted_ownship.enabled) {
    const auto& vp = cfg.vehicle.vehicle.params;
    constexpr double kToDeg = 180.0 / 3.14159265358979323846;
    using kernel::Field;
    t->crew_->set_range(Field::kRpm, -vp.max_rpm, vp.max_rpm);
    t->crew_->set_range(Field::kRudderDeg, -vp.actuators.rudder_limit_rad * kToDeg, vp.actuators.rudder_limit_rad * kToDeg);
    t->crew_->set_range(Field::kSternPlanesDeg, -vp.actuators.stern_planes_limit_rad * kToDeg,
                        vp.actuators.stern_planes_limit_rad * kToDeg);
    t->crew_->set_range(Field::kFairwaterPlanesDeg, -vp.actuators.fairwater_planes_limit_rad * kToDeg,
                        vp.actuators.fairwater_planes_limit_rad * kToDeg);
  }
  {
    std::string err;
    if (!t->crew_->configure(err)) diag.error(cfg.crew.keys_path, 0, "", err);
    for (const auto& w : cfg.crew.warnings) {
      if (opt.mode == Mode::kLive || cfg.crew.bench_mode) std::cerr << "keel: " << w << '\n';
    }
  }
  // CAN consoles (panels_can): a bus in live runs; a candump log played in (not in a
  // replay: those frames are in the input log); the decoder in every mode, just before
  // crew (its staged control inputs reach the arbiter in this tick), and the master-state
  // sender just after crew (it sends this tick's master state).
  if (opt.mode == Mode::kLive && !cfg.can.bus.empty()) {
    t->can_bus_ = std::make_unique<hal::CanBus>(hal::make_can_port(cfg.can.spec), cfg.can.bus_cfg);
    std::string err;
    if (!t->can_bus_->open(err)) {
      diag.error("[can] bus", 0, "", err);
      return nullptr;
    }
    t->kernel_->add_source(t->can_bus_.get());
    if (opt.demo) {
      t->demo_runner_ = DemoCrewRunner::create(*opt.demo, cfg.can.bus, cfg.crew.eot_speeds_kn, err);
      if (!t->demo_runner_) {
        diag.error("demo crew", 0, "", err);
        return nullptr;
      }
    }
  }
  if (opt.mode == Mode::kBatch && opt.demo) {
    std::string err;
    t->demo_source_ = std::make_unique<DemoCrewSource>(*opt.demo, cfg.crew.eot_speeds_kn, err);
    if (!t->demo_source_->ok()) {
      diag.error("demo crew", 0, "", err);
      return nullptr;
    }
    t->kernel_->add_source(t->demo_source_.get());
  }
  if (opt.mode != Mode::kReplay && !cfg.can.replay.empty()) {
    t->can_replay_ = std::make_unique<hal::CandumpReplaySource>();
    std::string err;
    if (!t->can_replay_->load(cfg.can.replay, 0, err)) {
      diag.error(cfg.can.replay, 0, "", err);
      return nullptr;
    }
    if (t->can_replay_->backwards() > 0) {
      std::cerr << "keel: " << cfg.can.replay << ": " << t->can_replay_->backwards()
                << " frame(s) stamped earlier than the frame before; played in file order\n";
    }
    t->kernel_->add_source(t->can_replay_.get());
  }
  t->can_ = std::make_unique<panels_can::CanConsoles>(cfg.can.consoles, *t->crew_, t->kernel_->rejections());
  hal::CanTx* can_tx = t->can_bus_ ? static_cast<hal::CanTx*>(t->can_bus_.get()) : t->demo_source_.get();
  t->can_out_ = std::make_unique<panels_can::CanMasterOut>(cfg.can.consoles, *t->crew_, *t->can_, t->ownship_,
                                                           can_tx);
  t->kernel_->add_component(t->can_.get());
  t->crew_->watch_io_alarms(&t->io_alarms_);
  t->crew_->watch_deadline(&t->kernel_->stats());
  t->crew_->watch_bus(t->can_.get());
  t->kernel_->add_component(t->crew_.get());
  // The own ship: reads the settled control positions in actuate, steps the dynamics and
  // writes ownship_ in step, before anything emits.
  if (cfg.vehicle.loaded && !cfg.scripted_ownship.enabled) {
    const auto& rpm_info = kernel::info(kernel::Field::kRpm);
    t->controls_.set(kernel::Field::kRpm, std::clamp(cfg.vehicle.initial.rpm, rpm_info.min, rpm_info.max));
    t->vehicle_ = std::make_unique<kernel::Vehicle>(
        cfg.vehicle.vehicle.params, cfg.vehicle.initial, origin, t->controls_, t->ownship_, t->kernel_->rejections(),
        &t->waves_);
    t->kernel_->add_component(t->vehicle_.get());
  }
  t->kernel_->add_component(t->can_out_.get());
  // Sensors: after the vehicle and DIS in the step phase (own ship and contacts of this
  // tick); the crew copies their readout into the master state in emit.
  if (t->dis_ != nullptr) t->contacts_ = std::make_unique<net::dis::DisContacts>(t->dis_->remote_entities(), origin);
  if (cfg.sensors.enabled) {
    auto s = std::make_unique<kernel::sensors::SensorsComponent>(cfg.sensors.config, t->controls_, t->ownship_,
                                                                 t->contacts_.get(), t->waves_, t->kernel_->rejections());
    t->sensors_ = s.get();
    t->crew_->set_sensor_readout(&s->readout());
    t->components_.push_back(std::move(s));
  }

  // Weapons: after the sensors in the step phase (own ship, contacts and a sent solution of
  // this tick); the crew copies their readout into the master state in emit.
  if (cfg.weapons.config.enabled) {
    if (t->dis_ != nullptr) t->weapons_net_ = std::make_unique<net::dis::DisWeapons>(*t->dis_, origin);
    auto w = std::make_unique<kernel::weapons::WeaponsComponent>(
        cfg.weapons.config, t->controls_, t->ownship_, t->contacts_.get(), t->scenario_contacts_,
        t->weapons_net_.get(), t->sensors_, t->crew_.get(), t->kernel_->rejections());
    t->weapons_ = w.get();
    t->crew_->set_weapons_readout(&w->readout());
    t->components_.push_back(std::move(w));
  }

  // DDS (live only; replays read ControlInput from the log): created here so a failure is
  // a configuration error; its I/O threads start at freeze. After the sensors (their
  // waterfall ring); its source drains after every other, as before.
  if (opt.mode == Mode::kLive && cfg.dds.enabled) {
    net::dds::Feeds feeds;
    feeds.kernel = t->kernel_.get();
    feeds.io_alarms = &t->io_alarms_;
    feeds.ownship = &t->ownship_;
    feeds.master = t->crew_->add_master_reader();
    if (t->dis_ != nullptr) feeds.remotes = &t->dis_->remote_entities();
    // Sonar waterfall rows (after the sensors exist; the sensors push them in step).
    if (t->sensors_ != nullptr && cfg.sensors.config.sonar.present) feeds.waterfall = t->sensors_->add_waterfall_reader();
    feeds.own_id = cfg.dis.id;
    std::string err;
    net::dds::DdsConfig dds_cfg = cfg.dds;
    dds_cfg.kernel_cpu = cfg.realtime.cpu;  // pinned kernel thread: dds-pub starts on its CPU
    t->dds_ = net::dds::Bridge::create(dds_cfg, feeds, cfg.kernel.rate_hz, err);
    if (!t->dds_) {
      diag.error("[dds]", 0, "", err + " (disable with keel run --no-dds)");
      return nullptr;
    }
    t->kernel_->add_source(t->dds_.get());
  }

  // Components, in tick order.
  for (auto& c : t->components_) t->kernel_->add_component(c.get());
  if (opt.mode == Mode::kBatch && !opt.csv_path.empty()) {
    if (opt.csv_forces && !t->vehicle_) {
      diag.error(opt.csv_path, 0, "",
                 "--forces: this run has no vehicle dynamics (a scripted own ship or no vehicle), so no forces");
      return nullptr;
    }
    std::string err;
    t->csv_ = CsvWriter::open(opt.csv_path, t->ownship_,
                              static_cast<int64_t>(std::llround(opt.csv_interval_s * 1e9)), err,
                              opt.csv_forces ? t->vehicle_.get() : nullptr);
    if (!t->csv_) {
      diag.error(opt.csv_path, 0, "", err);
      return nullptr;
    }
    t->kernel_->add_component(t->csv_.get());
  }
  if (opt.mode == Mode::kBatch && !opt.tracks_path.empty()) {
    std::string err;
    t->tracks_ = TracksWriter::open(opt.tracks_path, t->ownship_, t->weapons_, t->contacts_.get(),
                                    static_cast<int64_t>(std::llround(opt.csv_interval_s * 1e9)), err);
    if (!t->tracks_) {
      diag.error(opt.tracks_path, 0, "", err);
      return nullptr;
    }
    t->kernel_->add_component(t->tracks_.get());
  }
  // DDS emits last, after every component has written this tick's state.
  if (t->dds_) t->kernel_->add_component(t->dds_.get());

  if (!opt.log_path.empty()) {
    std::string err;
    t->log_ = kernel::InputLogWriter::open(opt.log_path, files.serialize(cfg.effective_text),
                                           opt.mode != Mode::kLive, err, &t->io_alarms_);
    if (!t->log_) {
      diag.error(opt.log_path, 0, "", err);
      return nullptr;
    }
    t->kernel_->add_recorder(t->log_.get());
  }
  if (!diag.ok()) return nullptr;
  return t;
}

void Topology::freeze() {
  kernel_->freeze();
  if (can_bus_) can_bus_->start();
  if (demo_runner_) demo_runner_->start();
  if (dis_transport_) dis_transport_->start();
}

}  // namespace keel::app
