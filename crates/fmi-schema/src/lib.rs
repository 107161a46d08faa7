//! The words of a model description that every part of the project reads the same way, as
//! types: a variable's causality, variability and initial attribute (FMI 2.0 section 2.2.7,
//! FMI 3.0 section 2.4.7.4), a variable's type (FMI 2.0's four, which the project's FMUs export,
//! and every type an importer exchanges), and the project's rule that turns an
//! FMI 2.0 value reference into its FMI 3.0 one ([`fmi3`]). No dependencies: the slave layer
//! (which every FMU links), the description reader, the code generator, the packer and the
//! engine all use it, so the rule and the names exist once.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// A word of a model description: its spelling in the XML both ways.
macro_rules! words {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $text:literal,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $($(#[$vdoc])* $variant,)*
        }

        impl $name {
            /// Every value, in the standard's order.
            pub const ALL: &'static [$name] = &[$($name::$variant,)*];

            /// The attribute value as the XML spells it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }

            /// The value the XML spells `text`; None for any other spelling.
            pub fn from_name(text: &str) -> Option<Self> {
                match text {
                    $($text => Some($name::$variant),)*
                    _ => None,
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

words! {
    /// A variable's causality (FMI 2.0 section 2.2.7; FMI 3.0 section 2.4.7.4 adds
    /// structuralParameter).
    Causality {
        /// `parameter`: set before initialisation, fixed or tunable.
        Parameter = "parameter",
        /// `calculatedParameter`: computed from parameters at initialisation.
        CalculatedParameter = "calculatedParameter",
        /// `input`.
        Input = "input",
        /// `output`.
        Output = "output",
        /// `local`: readable, not for connections.
        Local = "local",
        /// `independent`: the time.
        Independent = "independent",
        /// `structuralParameter` (FMI 3.0 only): a parameter that sizes arrays.
        StructuralParameter = "structuralParameter",
    }
}

words! {
    /// A variable's variability (FMI 2.0 section 2.2.7).
    Variability {
        /// `constant`.
        Constant = "constant",
        /// `fixed`: changes only before initialisation ends.
        Fixed = "fixed",
        /// `tunable`: may change between steps (parameters).
        Tunable = "tunable",
        /// `discrete`.
        Discrete = "discrete",
        /// `continuous`.
        Continuous = "continuous",
    }
}

words! {
    /// A variable's initial attribute (FMI 2.0 section 2.2.7), with its defaults applied;
    /// `none` where no initial attribute applies (inputs, independent).
    Initial {
        /// `exact`: the start value is the value.
        Exact = "exact",
        /// `approx`: the start value is a guess the model may change at initialisation.
        Approx = "approx",
        /// `calculated`: computed at initialisation.
        Calculated = "calculated",
        /// No initial attribute applies.
        None = "none",
    }
}

words! {
    /// The four FMI 2.0 scalar types (an Enumeration is an Integer): the types the project's
    /// FMUs export, in FMI 2.0 and, through [`fmi3`], in FMI 3.0.
    Fmi2Type {
        /// fmi2Real.
        Real = "Real",
        /// fmi2Integer (also Enumeration).
        Integer = "Integer",
        /// fmi2Boolean.
        Boolean = "Boolean",
        /// fmi2String.
        String = "String",
    }
}

words! {
    /// A variable's type as a description declares it and an importer exchanges it: FMI 2.0's
    /// four (an FMI 3.0 Float64 is a Real, an Int32 an Integer) and the types FMI 3.0 adds (an
    /// FMI 3.0 Enumeration is an Int64, as its accessors are). Clocks are not exchanged.
    VarType {
        /// A 64-bit float (fmi2Real, fmi3Float64).
        Real = "Real",
        /// A 32-bit signed integer (fmi2Integer, fmi3Int32).
        Integer = "Integer",
        /// A boolean.
        Boolean = "Boolean",
        /// A text.
        String = "String",
        /// fmi3Float32.
        Float32 = "Float32",
        /// fmi3Int8.
        Int8 = "Int8",
        /// fmi3UInt8.
        UInt8 = "UInt8",
        /// fmi3Int16.
        Int16 = "Int16",
        /// fmi3UInt16.
        UInt16 = "UInt16",
        /// fmi3UInt32.
        UInt32 = "UInt32",
        /// fmi3Int64 (and an FMI 3.0 Enumeration).
        Int64 = "Int64",
        /// fmi3UInt64.
        UInt64 = "UInt64",
        /// fmi3Binary: a byte string.
        Binary = "Binary",
    }
}

impl VarType {
    /// The type named `text` by [`VarType::name`] or by FMI 3.0 (`Float64` is a Real, `Int32`
    /// an Integer).
    pub fn from_any_name(text: &str) -> Option<VarType> {
        match text {
            "Float64" => Some(VarType::Real),
            "Int32" => Some(VarType::Integer),
            _ => VarType::from_name(text),
        }
    }

    /// The FMI 2.0 type it is, if it is one of the four.
    pub const fn fmi2(self) -> Option<Fmi2Type> {
        match self {
            VarType::Real => Some(Fmi2Type::Real),
            VarType::Integer => Some(Fmi2Type::Integer),
            VarType::Boolean => Some(Fmi2Type::Boolean),
            VarType::String => Some(Fmi2Type::String),
            _ => None,
        }
    }

    /// Whether it is one of FMI 2.0's four types.
    pub const fn is_fmi2(self) -> bool {
        self.fmi2().is_some()
    }

    /// Whether its values are numbers (all but String and Binary; a Boolean as 0 or 1).
    pub const fn is_numeric(self) -> bool {
        !matches!(self, VarType::String | VarType::Binary)
    }
}

impl From<Fmi2Type> for VarType {
    fn from(t: Fmi2Type) -> VarType {
        match t {
            Fmi2Type::Real => VarType::Real,
            Fmi2Type::Integer => VarType::Integer,
            Fmi2Type::Boolean => VarType::Boolean,
            Fmi2Type::String => VarType::String,
        }
    }
}

/// The project's FMI 3.0 value references, written once: unique per FMU in 3.0, per type in
/// 2.0, so a variable's FMI 3.0 reference is its FMI 2.0 one plus a fixed offset per type; the
/// independent variable `time` that FMI 3.0 requires is Float64 [`TIME_VALUE_REFERENCE`].
pub mod fmi3 {
    use super::Fmi2Type;

    /// The independent variable `time` (FMI 3.0 section 2.4.7.4 requires exactly one).
    pub const TIME_VALUE_REFERENCE: u32 = 40_000;

    /// The width of each type's range of FMI 3.0 value references: FMI 2.0 value references
    /// must stay below it.
    pub const TYPE_OFFSET_STRIDE: u32 = 10_000;

    /// The offset of a type's FMI 3.0 value references.
    pub const fn offset(ty: Fmi2Type) -> u32 {
        match ty {
            Fmi2Type::Real => 0,
            Fmi2Type::Integer => TYPE_OFFSET_STRIDE,
            Fmi2Type::Boolean => 2 * TYPE_OFFSET_STRIDE,
            Fmi2Type::String => 3 * TYPE_OFFSET_STRIDE,
        }
    }

    /// The FMI 3.0 value reference of the FMI 2.0 variable of type `ty` and reference `vr`
    /// (`vr` below [`TYPE_OFFSET_STRIDE`]: [`checked_value_reference`] says when it is not).
    pub const fn value_reference(ty: Fmi2Type, vr: u32) -> u32 {
        offset(ty) + vr
    }

    /// [`value_reference`], or None when `vr` lies outside the type's range.
    pub const fn checked_value_reference(ty: Fmi2Type, vr: u32) -> Option<u32> {
        if vr < TYPE_OFFSET_STRIDE {
            Some(value_reference(ty, vr))
        } else {
            None
        }
    }

    /// The FMI 2.0 value reference behind the FMI 3.0 reference `vr3` of type `ty`; None when
    /// `vr3` lies outside the type's range.
    pub const fn fmi2_value_reference(ty: Fmi2Type, vr3: u32) -> Option<u32> {
        let o = offset(ty);
        if vr3 >= o && vr3 - o < TYPE_OFFSET_STRIDE {
            Some(vr3 - o)
        } else {
            None
        }
    }

    /// The FMI 3.0 name of an FMI 2.0 type (a Real is a Float64, an Integer an Int32).
    pub const fn type_name(ty: Fmi2Type) -> &'static str {
        match ty {
            Fmi2Type::Real => "Float64",
            Fmi2Type::Integer => "Int32",
            Fmi2Type::Boolean => "Boolean",
            Fmi2Type::String => "String",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_word_reads_back_from_its_spelling() {
        for c in Causality::ALL {
            assert_eq!(Causality::from_name(c.name()), Some(*c));
        }
        for v in Variability::ALL {
            assert_eq!(Variability::from_name(v.name()), Some(*v));
        }
        for i in Initial::ALL {
            assert_eq!(Initial::from_name(i.name()), Some(*i));
        }
        for t in Fmi2Type::ALL {
            assert_eq!(Fmi2Type::from_name(t.name()), Some(*t));
            assert_eq!(VarType::from(*t).fmi2(), Some(*t));
        }
        for t in VarType::ALL {
            assert_eq!(VarType::from_name(t.name()), Some(*t));
            assert_eq!(VarType::from_any_name(t.name()), Some(*t));
            assert_eq!(
                t.is_fmi2(),
                Fmi2Type::from_name(t.name()).is_some(),
                "{t:?}"
            );
        }
        assert_eq!(VarType::from_any_name("Float64"), Some(VarType::Real));
        assert_eq!(VarType::from_any_name("Int32"), Some(VarType::Integer));
        assert_eq!(VarType::from_name("Float64"), None);
        assert_eq!(VarType::ALL.len(), 13);
        assert_eq!(Causality::from_name("Input"), None);
        assert_eq!(
            Causality::CalculatedParameter.to_string(),
            "calculatedParameter"
        );
    }

    #[test]
    fn value_references_map_both_ways_and_stay_in_their_types_range() {
        use fmi3::*;
        for &ty in Fmi2Type::ALL {
            for vr in [0, 1, 17, TYPE_OFFSET_STRIDE - 1] {
                let vr3 = value_reference(ty, vr);
                assert_eq!(checked_value_reference(ty, vr), Some(vr3));
                assert_eq!(fmi2_value_reference(ty, vr3), Some(vr), "{ty:?} {vr}");
            }
            assert_eq!(checked_value_reference(ty, TYPE_OFFSET_STRIDE), None);
            assert_eq!(
                fmi2_value_reference(ty, offset(ty) + TYPE_OFFSET_STRIDE),
                None
            );
            if offset(ty) > 0 {
                assert_eq!(fmi2_value_reference(ty, offset(ty) - 1), None);
            }
            assert_eq!(fmi2_value_reference(ty, TIME_VALUE_REFERENCE), None);
        }
        assert_eq!(value_reference(Fmi2Type::Integer, 0), 10_000);
        assert_eq!(type_name(Fmi2Type::Real), "Float64");
    }
}
