//! Prints `{"arm_rtf":…,"pour_s":…}`: the bare arm under the controller (20 simulated seconds)
//! and the wall time of one 400-ball pour. `hoi-bt bench sim` reports the same figures.

fn main() {
    let arm = hoi_sim::bench::arm_rtf(20.0);
    match hoi_sim::bench::pour_s() {
        Ok((pour_s, outcome)) => println!(
            "{{\"arm_rtf\":{:.2},\"pour_s\":{:.3},\"poured\":{},\"in_cup\":{}}}",
            arm.rtf(),
            pour_s,
            outcome.poured(),
            outcome.in_cup
        ),
        Err(e) => {
            eprintln!("pour failed: {e}");
            std::process::exit(1);
        }
    }
}
