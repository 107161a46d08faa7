fn main() {
    let t0 = std::time::Instant::now();
    let t = flexarm::control::tuning::tune(&flexarm::control::ControllerParams::paper_two_mode())
        .unwrap();
    println!("{t:#?} in {:?}", t0.elapsed());
}
