//! The tuning procedure (docs/controller-fmu.md, "Tuning") reproduces the controller's defaults and the start
//! values of modelDescription/IFNTSMC.xml.

use flexarm::control::{ControllerParams, FuzzyParams};

#[test]
fn the_tuning_procedure_reproduces_the_defaults() {
    let t = flexarm_cosim::tuning::tune(&ControllerParams::paper_two_mode()).unwrap();
    println!("{t:#?}");
    let p = ControllerParams::paper_two_mode();
    assert_eq!(p.kq[(1, 0)], t.kq21);
    assert_eq!(p.kqd[(1, 0)], t.kqd21);
    assert_eq!(p.c, [t.c; 2]);
    assert_eq!(
        p.fuzzy,
        FuzzyParams {
            d_s: t.d_s,
            d_sd: t.d_sd,
            y: t.y_ifntsmc,
            tau: t.tau,
            xi: t.xi
        }
    );
    // and the XML's start values are the same numbers
    let xml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/IFNTSMC.xml"
    ))
    .unwrap();
    let md = model_description::parse(&xml).unwrap();
    let start = |name: &str| -> f64 {
        let v = md
            .variable(name)
            .unwrap_or_else(|| panic!("{name} is not declared"));
        v.start.as_deref().unwrap().parse().unwrap()
    };
    assert_eq!(start("kq21"), t.kq21);
    assert_eq!(start("kqd21"), t.kqd21);
    assert_eq!(start("c1"), t.c);
    assert_eq!(start("c2"), t.c);
    assert_eq!(start("fz_Ds"), t.d_s);
    assert_eq!(start("fz_Dsd"), t.d_sd);
    assert_eq!(start("fz_Y"), t.y_ifntsmc);
    assert_eq!(start("vu_tau"), t.tau);
    assert_eq!(start("vu_xi"), t.xi);
    // the 1-mode set
    let t1 = flexarm_cosim::tuning::tune(&ControllerParams::paper_one_mode()).unwrap();
    let p1 = ControllerParams::paper_one_mode();
    assert_eq!(
        (p1.kq[(1, 0)], p1.kqd[(1, 0)], p1.c),
        (t1.kq21, t1.kqd21, [t1.c; 2])
    );
    assert_eq!(
        p1.fuzzy,
        FuzzyParams {
            d_s: t1.d_s,
            d_sd: t1.d_sd,
            y: t1.y_ifntsmc,
            tau: t1.tau,
            xi: t1.xi
        }
    );
}

#[test]
fn the_fuzzy_path_is_designed_for_the_stated_loop_gain_and_the_grids_end_inside() {
    use flexarm_cosim::tuning::grid::Edge;
    use flexarm_cosim::tuning::{LOOP_GAIN_TARGET, tune};
    let p = ControllerParams::paper_two_mode();
    let t = tune(&p).unwrap();
    // 2 G_max max|du_m/ds_dot| at the tuned universes is the design target exactly; the FMU's
    // fuzzy_slope_gain is this without the ds/de_dot factor inside G_max
    let slope = flexarm::control::fuzzy::max_slope_in_s_dot(&p.fuzzy, true);
    let gain = 2.0 * t.g_max * slope;
    assert!(
        (gain - LOOP_GAIN_TARGET).abs() < 1e-12,
        "designed loop gain {gain}"
    );
    // every grid search of the 2-mode set ended with its optimum inside the grid (docs/controller-fmu.md)
    for (name, edge) in &t.edges {
        assert_eq!(*edge, Edge::Interior, "{name}");
    }
}
