//! How much CPU a slave on a socket (`SlaveSocket::next_event`) burns while its NRT master
//! pauses between steps: a toy slave thread, a master that steps 10 times, waits `PAUSE`
//! (below the heartbeat limit) and steps again; prints the slave thread's CPU time (user +
//! system, from /proc/thread-self/stat, in clock ticks of 10 ms) over the whole run. A slave
//! whose next deadline stays in the past spins a core for the whole pause.
//!
//!   cargo run --release -p dcp --example idle_slave_cpu

use dcp::dcpx::{Causality, UdpEndpoints, Variable};
use dcp::master::{Binding, Master, MasterSettings};
use dcp::udp::SlaveSocket;
use dcp::{DataType, Event, OpMode, Slave, SlaveDescription, SlaveSettings, State};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::{Duration, Instant};

const PAUSE: Duration = Duration::from_millis(1500);

fn description(port: u16) -> SlaveDescription {
    let var = |name: &str, vr, causality, start| Variable {
        start,
        ..Variable::new(name, vr, causality, DataType::Float64)
    };
    SlaveDescription {
        name: "toy".into(),
        uuid: *b"0123456789abcdef",
        description: String::new(),
        op_modes: vec![OpMode::Nrt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((5, 1)),
        udp: Some(UdpEndpoints::one_port("127.0.0.1", port)),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![
            var("u", 1, Causality::Input, Some(0.0)),
            var("y", 2, Causality::Output, None),
        ],
    }
}

/// This thread's user + system CPU time in clock ticks (fields 14 and 15 of its stat).
fn thread_ticks() -> u64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    // the command name (field 2) is in parentheses and may hold spaces: count after it
    let rest = stat.rsplit_once(')').map_or("", |r| r.1);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let get = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<u64>().ok())
            .unwrap_or(0)
    };
    // after ")": field 3 is index 0, so fields 14 and 15 are indices 11 and 12
    get(11) + get(12)
}

fn main() {
    let mut sock = SlaveSocket::bind(SocketAddrV4::new(Ipv4Addr::LOCALHOST, 0)).unwrap();
    let port = sock.local_port().unwrap();
    let slave = std::thread::spawn(move || {
        let mut slave = Slave::new(SlaveSettings::new(description(port), port), Instant::now());
        let end = Instant::now() + Duration::from_secs(20);
        let before = thread_ticks();
        while Instant::now() < end {
            let Ok(Some(ev)) = sock.next_event(&mut slave, Duration::from_millis(100)) else {
                continue;
            };
            match ev {
                Event::Initialize => {
                    slave.set_output(2, 0.0);
                    slave.initialized(sock.outbox());
                }
                Event::Step { .. } => {
                    let u = slave.value(1).unwrap_or(0.0);
                    slave.set_output(2, u);
                    slave.step_done(sock.outbox());
                }
                Event::Reset if slave.state() == State::Alive => break,
                _ => {}
            }
            sock.flush();
        }
        thread_ticks() - before
    });
    let binding = Binding {
        inputs: vec![(1, DataType::Float64)],
        outputs: vec![(2, DataType::Float64)],
        ..Binding::default()
    };
    let s = MasterSettings::new(SocketAddrV4::new(Ipv4Addr::LOCALHOST, port));
    let mut m = Master::connect(s, &description(port), &binding).unwrap();
    m.initialize(&[0.0]).unwrap();
    m.run(0).unwrap();
    for k in 0..10 {
        m.step(&[f64::from(k)], 2).unwrap();
    }
    std::thread::sleep(PAUSE);
    for k in 0..10 {
        m.step(&[f64::from(k)], 2).unwrap();
    }
    m.stop().unwrap();
    m.deregister().unwrap();
    let ticks = slave.join().unwrap();
    println!(
        "slave thread CPU over a run with a {} ms pause between NRT steps: {} ticks ({} ms)",
        PAUSE.as_millis(),
        ticks,
        ticks * 10
    );
}
