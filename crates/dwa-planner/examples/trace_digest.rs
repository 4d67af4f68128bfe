//! Prints a digest of every per-cycle trace (candidates included) of the maps named on the
//! command line, under the paper's presets, with and without a sensor range and with a disc
//! and a rectangle footprint: two builds that print the same lines run the same cycles.
//!
//! ```sh
//! cargo run --release -p dwa-planner --example trace_digest -- maps/*.ron
//! ```

use dwa_planner::{load_map, Footprint, FuzzySystem, Params, Run, PAPER_PAIRS};

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Digest {
    fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
    fn f(&mut self, x: f64) {
        self.word(x.to_bits());
    }
}

fn main() {
    let fuzzy = FuzzySystem::paper();
    for path in std::env::args().skip(1) {
        let Ok(map) = load_map(std::path::Path::new(&path)) else {
            println!("{path}: cannot load");
            continue;
        };
        let mut presets = vec![("improved".to_string(), Params::paper_improved())];
        for (beta, gamma) in PAPER_PAIRS {
            presets.push((
                format!("original {beta}/{gamma}"),
                Params::paper_original(beta, gamma),
            ));
        }
        for (name, base) in presets {
            for sensor in [None, Some(3.0)] {
                for rect in [false, true] {
                    let mut params = base.clone();
                    params.sensor_range_m = sensor;
                    if rect {
                        params.footprint = Footprint::Rectangle {
                            length_m: 0.5,
                            width_m: 0.3,
                            center_offset_m: 0.05,
                        };
                    }
                    let mut run = Run::new(&map, params, fuzzy.clone()).expect("run");
                    run.set_capture_candidates(true);
                    run.set_capture_history(usize::MAX);
                    let metrics = run.run_to_end();
                    let mut d = Digest(0xcbf2_9ce4_8422_2325);
                    for r in run.trace() {
                        for x in [
                            r.time_s,
                            r.pose.x,
                            r.pose.y,
                            r.pose.heading_rad,
                            r.twist.v_mps,
                            r.twist.omega_radps,
                            r.clearance_m,
                            r.d_o_m,
                            r.d_g_m,
                            r.weights.alpha,
                            r.weights.beta,
                            r.weights.gamma,
                            r.weights.theta,
                            r.window.v_lo,
                            r.window.v_hi,
                            r.window.omega_lo,
                            r.window.omega_hi,
                        ] {
                            d.f(x);
                        }
                        r.rule_strengths.iter().for_each(|&s| d.f(s));
                        d.word(r.candidate_count as u64);
                        d.word(r.admissible_count as u64);
                        d.word(u64::from(r.braked));
                        d.word(r.chosen_index.map_or(u64::MAX, |i| i as u64));
                        for c in r.candidates.iter().flatten() {
                            for x in [
                                c.twist.v_mps,
                                c.twist.omega_radps,
                                c.head,
                                c.dist,
                                c.vel,
                                c.goal,
                                c.score,
                                c.clearance_m,
                                c.endpoint.x,
                                c.endpoint.y,
                                c.endpoint.heading_rad,
                            ] {
                                d.f(x);
                            }
                            d.word(u64::from(c.admissible) | u64::from(c.colliding) << 1);
                        }
                    }
                    println!(
                        "{path} {name} sensor {sensor:?} rect {rect}: {:?} {} cycles, {:016x}",
                        metrics.outcome, metrics.steps, d.0
                    );
                }
            }
        }
    }
}
