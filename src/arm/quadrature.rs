//! The one quadrature rule of the arm model: Gauss-Legendre of degree 48 over link 2, exact to
//! rounding for the hyperbolic/trigonometric shapes of the first modes (used by `modes` for
//! the normalisation and by `integrals` for the modal integrals).

use gauss_quad::GaussLegendre;
use std::num::NonZeroUsize;

pub(crate) fn quadrature() -> GaussLegendre {
    GaussLegendre::new(NonZeroUsize::new(48).expect("48 is non-zero"))
}
