//! The operator set the two quaternion algebras share, defined once: [`crate::Quaternion`]
//! and [`crate::SplitQuaternion`] are both four real components `w + xi + yj + zk` that add,
//! subtract, negate and scale componentwise, and convert to and from `[w, x, y, z]`. Only
//! their products differ (Hamilton's and the split one), and each type defines its own.

/// Implements, for a type with the public fields `w, x, y, z: f64` and its own
/// `Mul<Self>`: `+`, `-`, unary `-`, `* f64`, `f64 *`, `/ f64`, their assigning forms, `*=`
/// by the type's product, and `From<[f64; 4]>` / `Into<[f64; 4]>` in the order `w, x, y, z`.
macro_rules! four_component_ops {
    ($T:ident) => {
        impl ::core::ops::Add for $T {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                $T {
                    w: self.w + o.w,
                    x: self.x + o.x,
                    y: self.y + o.y,
                    z: self.z + o.z,
                }
            }
        }
        impl ::core::ops::Sub for $T {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                $T {
                    w: self.w - o.w,
                    x: self.x - o.x,
                    y: self.y - o.y,
                    z: self.z - o.z,
                }
            }
        }
        impl ::core::ops::Neg for $T {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                $T {
                    w: -self.w,
                    x: -self.x,
                    y: -self.y,
                    z: -self.z,
                }
            }
        }
        impl ::core::ops::Mul<f64> for $T {
            type Output = Self;
            #[inline]
            fn mul(self, s: f64) -> Self {
                $T {
                    w: self.w * s,
                    x: self.x * s,
                    y: self.y * s,
                    z: self.z * s,
                }
            }
        }
        impl ::core::ops::Mul<$T> for f64 {
            type Output = $T;
            #[inline]
            fn mul(self, q: $T) -> $T {
                q * self
            }
        }
        impl ::core::ops::Div<f64> for $T {
            type Output = Self;
            #[inline]
            fn div(self, s: f64) -> Self {
                $T {
                    w: self.w / s,
                    x: self.x / s,
                    y: self.y / s,
                    z: self.z / s,
                }
            }
        }
        impl ::core::ops::AddAssign for $T {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl ::core::ops::SubAssign for $T {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl ::core::ops::MulAssign for $T {
            #[inline]
            fn mul_assign(&mut self, o: Self) {
                *self = *self * o;
            }
        }
        impl ::core::ops::MulAssign<f64> for $T {
            #[inline]
            fn mul_assign(&mut self, s: f64) {
                *self = *self * s;
            }
        }
        impl ::core::ops::DivAssign<f64> for $T {
            #[inline]
            fn div_assign(&mut self, s: f64) {
                *self = *self / s;
            }
        }
        impl From<[f64; 4]> for $T {
            /// From `[w, x, y, z]`.
            #[inline]
            fn from(a: [f64; 4]) -> Self {
                $T {
                    w: a[0],
                    x: a[1],
                    y: a[2],
                    z: a[3],
                }
            }
        }
        impl From<$T> for [f64; 4] {
            /// As `[w, x, y, z]`.
            #[inline]
            fn from(q: $T) -> [f64; 4] {
                [q.w, q.x, q.y, q.z]
            }
        }
    };
}

pub(crate) use four_component_ops;
