//! The FMI 3.0 value references the layer maps requests back from are those the description
//! writer gives the variables (`model_description::fmi3`): the two rules are written in two
//! crates (the layer must not parse XML), so this test holds them together.

use fmi_slave::description::VarType;
use fmi_slave::fmi3;

#[test]
fn the_layer_and_the_description_writer_apply_one_rule() {
    assert_eq!(
        fmi3::TIME_VALUE_REFERENCE,
        model_description::fmi3::TIME_VALUE_REFERENCE
    );
    assert_eq!(
        fmi3::TYPE_OFFSET_STRIDE,
        model_description::fmi3::TYPE_OFFSET_STRIDE
    );
    for (ty, name) in [
        (VarType::Real, "Real"),
        (VarType::Integer, "Integer"),
        (VarType::Boolean, "Boolean"),
        (VarType::String, "String"),
    ] {
        for vr in [0, 1, 7, 123, fmi3::TYPE_OFFSET_STRIDE - 1] {
            let written = model_description::fmi3::value_reference(name, vr);
            assert_eq!(written, Some(fmi3::value_reference(ty, vr)), "{name} {vr}");
            assert_eq!(fmi3::fmi2_value_reference(ty, written.unwrap()), Some(vr));
        }
        assert_eq!(
            model_description::fmi3::value_reference(name, fmi3::TYPE_OFFSET_STRIDE),
            None,
            "an FMI 2.0 reference at the stride has no FMI 3.0 one"
        );
    }
}
