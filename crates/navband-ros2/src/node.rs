//! The wire: a ROS 2 node on RustDDS (ros2-client) that takes messages off the subscriptions
//! into the [`Bridge`] and publishes what its control cycle returns. A cycle runs as soon as new
//! odometry arrives, unless one ran less than half a control period (1 / controller_frequency)
//! ago, so a command answers the odometry it was computed from; while odometry is more than 1.5
//! periods late a cycle still runs every period (the navigator on the odometry advanced by its
//! speeds; past odom_timeout the robot is held still and the status says why).

use crate::bridge::{Bridge, Output};
use crate::msg::{self, RosMessage};
use crate::params::ObstacleSource;
use ros2_client::{
    qos::{Durability, History},
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription,
};
use rustdds::mio1::{Events, Interest, Poll, Token};
use rustdds::DomainParticipantBuilder;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::time::{Duration, Instant};

/// A topic name as ROS 2 takes it (`/cmd_vel`, `robot/odom`), or None.
pub fn topic_name(s: &str) -> Option<Name> {
    Name::parse(s).ok()
}

/// Where the node talks and under which name.
#[derive(Debug, Clone)]
pub struct WireOptions {
    /// The DDS domain (ROS_DOMAIN_ID).
    pub domain_id: u16,
    /// Discovery and traffic on 127.0.0.1 only.
    pub loopback: bool,
    /// The node's name.
    pub node_name: String,
    /// Stop after this long (s); None: run until killed.
    pub run_for_s: Option<f64>,
    /// Stop when this is set (a node run in a thread of another program).
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

/// Why the node could not start.
#[derive(Debug, thiserror::Error)]
pub enum WireError {
    /// DDS refused to create an entity.
    #[error("DDS: {0}")]
    Dds(String),
    /// A topic name ROS 2 does not accept.
    #[error("parameter `{key}`: `{name}` is not a ROS 2 topic name")]
    Topic {
        /// The parameter.
        key: &'static str,
        /// Its value.
        name: String,
    },
}

fn dds<E: std::fmt::Debug>(e: E) -> WireError {
    WireError::Dds(format!("{e:?}"))
}

/// Subscriptions' QoS: best effort takes both best-effort and reliable publishers (sensor data).
fn sensor_qos() -> QosProfile {
    QosProfile::subscription_default()
        .reliability_best_effort()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 5 })
}

/// Reliable, transient local, the last one kept: the map as map_server publishes it, and the
/// route out, which a late subscriber still gets.
fn latched_qos() -> QosProfile {
    QosProfile::publisher_default()
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

/// Goals and outputs: reliable, volatile (rviz and Nav2 defaults).
fn reliable_qos() -> QosProfile {
    QosProfile::publisher_default()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

struct Wire {
    node: Node,
}

impl Wire {
    fn name(key: &'static str, s: &str) -> Result<Name, WireError> {
        topic_name(s).ok_or_else(|| WireError::Topic { key, name: s.into() })
    }

    fn subscribe<M: RosMessage + DeserializeOwned + 'static>(
        &mut self,
        key: &'static str,
        topic: &str,
        qos: &QosProfile,
    ) -> Result<Subscription<M>, WireError> {
        let t = self
            .node
            .create_topic(&Self::name(key, topic)?, MessageTypeName::new(M::PACKAGE, M::NAME), qos)
            .map_err(dds)?;
        self.node.create_subscription::<M>(&t, Some(qos.clone())).map_err(dds)
    }

    fn publish<M: RosMessage + Serialize>(
        &mut self,
        key: &'static str,
        topic: &str,
        qos: QosProfile,
    ) -> Result<Publisher<M>, WireError> {
        let t = self
            .node
            .create_topic(
                &Self::name(key, topic)?,
                MessageTypeName::new(M::PACKAGE, M::NAME),
                &qos,
            )
            .map_err(dds)?;
        self.node.create_publisher::<M>(&t, Some(qos)).map_err(dds)
    }
}

enum CmdPublisher {
    Plain(Publisher<msg::Twist>),
    Stamped(Publisher<msg::TwistStamped>),
}

struct Outputs {
    cmd: CmdPublisher,
    plan: Publisher<msg::Path>,
    local_plan: Publisher<msg::Path>,
    candidates: Publisher<msg::MarkerArray>,
    predicted: Publisher<msg::MarkerArray>,
    status: Publisher<msg::StringMsg>,
    base_frame: String,
}

impl Outputs {
    fn send(&self, out: Output) {
        // A failed write (no reader yet, a full queue) is not the robot's problem: the next
        // cycle writes again.
        let twist = msg::Twist {
            linear: msg::Vector3 {
                x: out.cmd.0,
                y: 0.0,
                z: 0.0,
            },
            angular: msg::Vector3 {
                x: 0.0,
                y: 0.0,
                z: out.cmd.1,
            },
        };
        match &self.cmd {
            CmdPublisher::Plain(p) => drop(p.publish(twist)),
            CmdPublisher::Stamped(p) => drop(p.publish(msg::TwistStamped {
                header: msg::Header {
                    stamp: out.cmd_stamp,
                    frame_id: self.base_frame.clone(),
                },
                twist,
            })),
        }
        if let Some(m) = out.plan {
            drop(self.plan.publish(m));
        }
        if let Some(m) = out.local_plan {
            drop(self.local_plan.publish(m));
        }
        if let Some(m) = out.candidates {
            drop(self.candidates.publish(m));
        }
        if let Some(m) = out.predicted {
            drop(self.predicted.publish(m));
        }
        if let Some(s) = out.status {
            if let Ok(data) = serde_json::to_string(&s) {
                drop(self.status.publish(msg::StringMsg { data }));
            }
        }
    }
}

/// Most samples taken off one subscription per wake-up (the rest wait for the next).
const MAX_TAKE: usize = 1000;

/// Drains `sub` into `f`; returns how many samples it took. A sample that does not decode as
/// `M` (a malformed message) is dropped; the count of such is added to `bad`.
fn drain<M: DeserializeOwned + 'static>(sub: &Subscription<M>, bad: &mut u64, mut f: impl FnMut(M)) -> usize {
    let mut n = 0;
    for _ in 0..MAX_TAKE {
        match sub.take() {
            Ok(Some((m, _))) => {
                f(m);
                n += 1;
            }
            Ok(None) => break,
            Err(_) => *bad += 1,
        }
    }
    n
}

/// Runs the node until killed (or for `opts.run_for_s`).
pub fn run(mut bridge: Bridge, opts: &WireOptions) -> Result<(), WireError> {
    let mut builder = DomainParticipantBuilder::new(opts.domain_id);
    if opts.loopback {
        builder = builder.with_only_networks([std::net::Ipv4Addr::LOCALHOST]);
    }
    let ctx = Context::from_domain_participant(builder.build().map_err(dds)?).map_err(dds)?;
    let node = ctx
        .new_node(NodeName::new("/", &opts.node_name).map_err(dds)?, NodeOptions::new())
        .map_err(dds)?;
    let mut w = Wire { node };
    let p = bridge.config().node.clone();
    let mut odom = w.subscribe::<msg::Odometry>("odom_topic", &p.odom_topic, &sensor_qos())?;
    let mut goal = w.subscribe::<msg::PoseStamped>("goal_topic", &p.goal_topic, &reliable_qos())?;
    let mut speed_limit = match p.speed_limit_topic.is_empty() {
        true => None,
        false => Some(w.subscribe::<msg::SpeedLimit>("speed_limit_topic", &p.speed_limit_topic, &reliable_qos())?),
    };
    let mut map = match p.map_topic.is_empty() {
        true => None,
        false => Some(w.subscribe::<msg::OccupancyGrid>("map_topic", &p.map_topic, &latched_qos())?),
    };
    let mut obstacles = match p.obstacle_source {
        ObstacleSource::Obstacles => {
            Some(w.subscribe::<msg::ObstacleArrayMsg>("obstacles_topic", &p.obstacles_topic, &sensor_qos())?)
        }
        _ => None,
    };
    let mut scan = match p.obstacle_source {
        ObstacleSource::Scan => Some(w.subscribe::<msg::LaserScan>("scan_topic", &p.scan_topic, &sensor_qos())?),
        _ => None,
    };
    let mut costmap = match p.obstacle_source {
        ObstacleSource::Costmap => {
            Some(w.subscribe::<msg::OccupancyGrid>("costmap_topic", &p.costmap_topic, &sensor_qos())?)
        }
        _ => None,
    };
    let out = Outputs {
        cmd: if p.enable_stamped_cmd_vel {
            CmdPublisher::Stamped(w.publish("cmd_vel_topic", &p.cmd_vel_topic, reliable_qos())?)
        } else {
            CmdPublisher::Plain(w.publish("cmd_vel_topic", &p.cmd_vel_topic, reliable_qos())?)
        },
        // The route is published when it changes; rviz opened later still gets the last one.
        plan: w.publish("plan_topic", &p.plan_topic, latched_qos())?,
        local_plan: w.publish("local_plan_topic", &p.local_plan_topic, reliable_qos())?,
        candidates: w.publish("candidates_topic", &p.candidates_topic, reliable_qos())?,
        predicted: w.publish(
            "predicted_obstacles_topic",
            &p.predicted_obstacles_topic,
            reliable_qos(),
        )?,
        status: w.publish("status_topic", &p.status_topic, reliable_qos())?,
        base_frame: p.robot_base_frame.clone(),
    };

    let mut poll = Poll::new().map_err(dds)?;
    let reg = poll.registry();
    reg.register(&mut odom, Token(0), Interest::READABLE).map_err(dds)?;
    reg.register(&mut goal, Token(1), Interest::READABLE).map_err(dds)?;
    if let Some(s) = map.as_mut() {
        reg.register(s, Token(2), Interest::READABLE).map_err(dds)?;
    }
    if let Some(s) = obstacles.as_mut() {
        reg.register(s, Token(3), Interest::READABLE).map_err(dds)?;
    }
    if let Some(s) = scan.as_mut() {
        reg.register(s, Token(4), Interest::READABLE).map_err(dds)?;
    }
    if let Some(s) = costmap.as_mut() {
        reg.register(s, Token(5), Interest::READABLE).map_err(dds)?;
    }
    if let Some(s) = speed_limit.as_mut() {
        reg.register(s, Token(6), Interest::READABLE).map_err(dds)?;
    }
    let mut events = Events::with_capacity(16);
    let period = 1.0 / p.controller_frequency;
    let t0 = Instant::now();
    let now = || t0.elapsed().as_secs_f64();
    let (mut last_cycle, mut last_odom) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut pending = false;
    let mut undecodable = 0u64;
    loop {
        let next = if pending {
            last_cycle + 0.5 * period
        } else {
            (last_cycle + period).max(last_odom + 1.5 * period)
        };
        let wait = (next - now()).clamp(0.0, period);
        // Edge-triggered readiness: every subscription is drained after each wake-up.
        let _ = poll.poll(&mut events, Some(Duration::from_secs_f64(wait)));
        let t = now();
        let b = &mut undecodable;
        if let Some(s) = &map {
            drain(s, b, |m| bridge.on_map(&m, t));
        }
        drain(&goal, b, |m| bridge.on_goal(&m, t));
        if let Some(s) = &speed_limit {
            drain(s, b, |m| bridge.on_speed_limit(&m, t));
        }
        if let Some(s) = &obstacles {
            drain(s, b, |m| bridge.on_obstacles(&m, t));
        }
        let new_odom = drain(&odom, b, |m| bridge.on_odom(&m, t)) > 0;
        if let Some(s) = &scan {
            drain(s, b, |m| bridge.on_scan(&m, t));
        }
        if let Some(s) = &costmap {
            drain(s, b, |m| bridge.on_costmap(&m, t));
        }
        bridge.set_undecodable(undecodable);
        if new_odom {
            (pending, last_odom) = (true, t);
        }
        // New odometry starts a cycle at once unless one ran less than half a period ago (then
        // half a period after it), so a command answers the odometry it follows; while odometry
        // is more than 1.5 periods late, or absent, the timer runs one every period.
        let due =
            (pending && t - last_cycle >= 0.5 * period) || (t - last_cycle >= period && t - last_odom >= 1.5 * period);
        if due {
            (pending, last_cycle) = (false, t);
            out.send(bridge.control(t));
        }
        let stopped = opts
            .stop
            .as_ref()
            .is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed));
        if stopped || opts.run_for_s.is_some_and(|limit| t >= limit) {
            // A last zero command: the robot is not left driving on the previous one.
            out.send(Output::default());
            return Ok(());
        }
    }
}
