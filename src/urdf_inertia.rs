//! Link inertias from collision geometry, for URDF files every loader accepts.
//!
//! A link's `<inertial>` keeps its mass; its centre of mass and inertia tensor are those
//! of its collision shapes taken as one solid of uniform density (boxes, cylinders about
//! their z axis, spheres; overlaps counted twice), each shape's tensor rotated by its
//! `rpy` and moved to the common centre of mass (parallel axes). The tensor of a real
//! solid satisfies the triangle inequality (`A + B >= C` for its principal moments),
//! which MuJoCo requires; the values written are rounded to [`SIGNIFICANT`] digits and
//! checked again. [`check`] compares a file with the computed values; [`rewrite`]
//! replaces each `<inertial>`'s `<origin>` and `<inertia>` elements in the text.

use std::path::Path;

use miette::Diagnostic;
use nalgebra::{Matrix3, Rotation3, Vector3};
use thiserror::Error;
use urdf_rs::Geometry;

/// Significant digits written.
pub const SIGNIFICANT: usize = 6;

/// A file value differs from the computed one by more than this, relative to the
/// largest moment of the link (values written with 3 significant digits pass).
pub const TOLERANCE: f64 = 1e-2;

/// Why a URDF file's inertias could not be computed or rewritten.
#[derive(Debug, Error, Diagnostic)]
pub enum InertiaError {
    #[error("cannot read `{path}`: {message}")]
    #[diagnostic(
        code(capel::urdf::read),
        help("check the path and that the file is URDF")
    )]
    /// The file could not be read or parsed.
    Read {
        /// The URDF file.
        path: String,
        /// Why.
        message: String,
    },

    #[error("link `{link}` of `{path}`: {message}")]
    #[diagnostic(
        code(capel::urdf::geometry),
        help("give the link box, cylinder or sphere colliders, or compute its inertia by hand")
    )]
    /// A link whose colliders give no inertia.
    Geometry {
        /// The URDF file.
        path: String,
        /// The link.
        link: String,
        /// What is wrong.
        message: String,
    },

    #[error("`{path}`: the text of link `{link}`'s `<inertial>` is not as expected")]
    #[diagnostic(
        code(capel::urdf::rewrite),
        help(
            "write `<inertial>` with one `<origin .../>`, `<mass .../>` and `<inertia .../>` element each"
        )
    )]
    /// A link's `<inertial>` text is not in the shape [`rewrite`] replaces.
    Rewrite {
        /// The URDF file.
        path: String,
        /// The link.
        link: String,
    },
}

/// The computed inertial of one link.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// The link's name.
    pub link: String,
    /// Its mass, kept from the file, kilograms.
    pub mass: f64,
    /// Centre of mass in the link frame.
    pub com: [f64; 3],
    /// `[ixx, ixy, ixz, iyy, iyz, izz]` about the centre of mass, link axes.
    pub inertia: [f64; 6],
}

/// A value rounded to [`SIGNIFICANT`] digits, as written (`0` stays `0`).
pub fn round(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return if x.is_finite() { 0.0 } else { x };
    }
    format!("{:.*e}", SIGNIFICANT - 1, x).parse().unwrap_or(x)
}

fn text(x: f64) -> String {
    let r = round(x);
    if r.abs() < 1e-12 {
        "0".to_string()
    } else {
        format!("{r}")
    }
}

fn rotation(rpy: &[f64; 3]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
}

/// The inertial of every link with an `<inertial>` and colliders.
pub fn compute(path: &Path) -> Result<Vec<Inertial>, InertiaError> {
    let p = path.display().to_string();
    compute_robot(&read(path, &p)?, &p)
}

fn read(path: &Path, p: &str) -> Result<urdf_rs::Robot, InertiaError> {
    urdf_rs::read_file(path).map_err(|e| InertiaError::Read {
        path: p.to_string(),
        message: e.to_string(),
    })
}

/// [`compute`] on a URDF already read from `p`.
fn compute_robot(robot: &urdf_rs::Robot, p: &str) -> Result<Vec<Inertial>, InertiaError> {
    let p = p.to_string();
    let mut out = Vec::new();
    for link in &robot.links {
        if link.collision.is_empty() {
            continue;
        }
        let mass = link.inertial.mass.value;
        // (volume, centre, tensor per unit mass in link axes about the shape's centre)
        let mut parts: Vec<(f64, Vector3<f64>, Matrix3<f64>)> = Vec::new();
        for c in &link.collision {
            let (volume, unit) = match &c.geometry {
                Geometry::Box { size } => {
                    let [a, b, h] = size.0;
                    (
                        a * b * h,
                        Matrix3::from_diagonal(&Vector3::new(
                            (b * b + h * h) / 12.0,
                            (a * a + h * h) / 12.0,
                            (a * a + b * b) / 12.0,
                        )),
                    )
                }
                Geometry::Cylinder { radius, length } => {
                    let (r, h) = (*radius, *length);
                    let side = (3.0 * r * r + h * h) / 12.0;
                    (
                        std::f64::consts::PI * r * r * h,
                        Matrix3::from_diagonal(&Vector3::new(side, side, r * r / 2.0)),
                    )
                }
                Geometry::Sphere { radius } => {
                    let r = *radius;
                    (
                        4.0 / 3.0 * std::f64::consts::PI * r * r * r,
                        Matrix3::from_diagonal(&Vector3::repeat(0.4 * r * r)),
                    )
                }
                other => {
                    return Err(InertiaError::Geometry {
                        path: p.clone(),
                        link: link.name.clone(),
                        message: format!("unsupported collider {other:?}"),
                    });
                }
            };
            let rot = rotation(&c.origin.rpy.0).into_inner();
            let centre = Vector3::from(c.origin.xyz.0);
            parts.push((volume, centre, rot * unit * rot.transpose()));
        }
        let total: f64 = parts.iter().map(|(v, _, _)| v).sum();
        if total <= 0.0 || mass <= 0.0 {
            return Err(InertiaError::Geometry {
                path: p.clone(),
                link: link.name.clone(),
                message: "colliders of zero volume or a link of zero mass".into(),
            });
        }
        let com = parts
            .iter()
            .fold(Vector3::zeros(), |acc, (v, c, _)| acc + c * (v / total));
        let mut tensor = Matrix3::zeros();
        for (v, c, unit) in &parts {
            let m = mass * v / total;
            let d = c - com;
            tensor += unit * m + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m;
        }
        out.push(Inertial {
            link: link.name.clone(),
            mass,
            com: [com.x, com.y, com.z],
            inertia: [
                tensor[(0, 0)],
                tensor[(0, 1)],
                tensor[(0, 2)],
                tensor[(1, 1)],
                tensor[(1, 2)],
                tensor[(2, 2)],
            ],
        });
    }
    Ok(out)
}

/// The principal moments of a rounded tensor satisfy `A + B >= C` (each pair).
pub fn triangle_holds(i: &[f64; 6]) -> bool {
    let m = Matrix3::new(i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5]);
    let e = m.symmetric_eigen().eigenvalues;
    let (a, b, c) = (e[0], e[1], e[2]);
    let slack = 1e-12 * (a.abs() + b.abs() + c.abs());
    a + b + slack >= c && a + c + slack >= b && b + c + slack >= a
}

/// One difference between a file and the computed inertial.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// The link.
    pub link: String,
    /// The value, as found and as computed.
    pub what: String,
}

/// The links whose `<inertial>` differs from the computed one (origin, tensor), or
/// whose tensor breaks the triangle inequality.
pub fn check(path: &Path) -> Result<Vec<Mismatch>, InertiaError> {
    let p = path.display().to_string();
    let robot = read(path, &p)?;
    Ok(mismatches(&robot, &compute_robot(&robot, &p)?))
}

/// How `robot`'s inertials differ from the computed ones, `wants`.
fn mismatches(robot: &urdf_rs::Robot, wants: &[Inertial]) -> Vec<Mismatch> {
    let mut out = Vec::new();
    for want in wants {
        let Some(link) = robot.links.iter().find(|l| l.name == want.link) else {
            continue;
        };
        let i = &link.inertial;
        let have = [
            i.inertia.ixx,
            i.inertia.ixy,
            i.inertia.ixz,
            i.inertia.iyy,
            i.inertia.iyz,
            i.inertia.izz,
        ];
        let scale = want.inertia.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let names = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
        for ((n, h), w) in names.iter().zip(have).zip(want.inertia) {
            if (h - w).abs() > TOLERANCE * scale {
                out.push(Mismatch {
                    link: want.link.clone(),
                    what: format!("{n} is {h}, the colliders give {}", text(w)),
                });
            }
        }
        let size = link
            .collision
            .iter()
            .map(|c| c.origin.xyz.0.iter().map(|x| x.abs()).fold(0.0, f64::max))
            .fold(1e-3, f64::max);
        for (k, (h, w)) in i.origin.xyz.0.iter().zip(want.com).enumerate() {
            if (h - w).abs() > TOLERANCE * size {
                out.push(Mismatch {
                    link: want.link.clone(),
                    what: format!(
                        "centre of mass {} is {h}, the colliders give {}",
                        ["x", "y", "z"][k],
                        text(w)
                    ),
                });
            }
        }
        if i.origin.rpy.0.iter().any(|x| x.abs() > 1e-12) {
            out.push(Mismatch {
                link: want.link.clone(),
                what: "the inertial frame is rotated; the computed tensor is in link axes".into(),
            });
        }
        if !triangle_holds(&have) {
            out.push(Mismatch {
                link: want.link.clone(),
                what: "principal moments break A + B >= C".into(),
            });
        }
    }
    out
}

/// A URDF text read from `p`.
fn parse(text: &str, p: &str) -> Result<urdf_rs::Robot, InertiaError> {
    urdf_rs::read_from_string(text).map_err(|e| InertiaError::Read {
        path: p.to_string(),
        message: e.to_string(),
    })
}

/// `text_in` (the text of `path`) with every computed link's `<inertial>` origin and
/// inertia replaced.
pub fn rewrite(path: &Path, text_in: &str) -> Result<String, InertiaError> {
    let p = path.display().to_string();
    let mut s = text_in.to_string();
    for want in compute_robot(&parse(text_in, &p)?, &p)? {
        let err = || InertiaError::Rewrite {
            path: p.clone(),
            link: want.link.clone(),
        };
        let head = format!("<link name=\"{}\"", want.link);
        let at = s.find(&head).ok_or_else(err)?;
        // The link's own element: its `<inertial>`, not a later link's.
        let link_end = at + s[at..].find("</link>").ok_or_else(err)?;
        let start = at + s[at..link_end].find("<inertial>").ok_or_else(err)?;
        let end = start + s[start..link_end].find("</inertial>").ok_or_else(err)?;
        let block = &s[start..end];
        let origin = format!(
            "<origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
            text(want.com[0]),
            text(want.com[1]),
            text(want.com[2])
        );
        let [xx, xy, xz, yy, yz, zz] = want.inertia.map(text);
        let inertia = format!(
            "<inertia ixx=\"{xx}\" ixy=\"{xy}\" ixz=\"{xz}\" iyy=\"{yy}\" iyz=\"{yz}\" izz=\"{zz}\"/>"
        );
        let replace = |block: &str, tag: &str, with: &str| -> Option<String> {
            let a = block.find(tag)?;
            let b = a + block[a..].find("/>")? + 2;
            Some(format!("{}{with}{}", &block[..a], &block[b..]))
        };
        let new_block = match replace(block, "<origin ", &origin) {
            Some(b) => b,
            None => {
                // No origin: add one before the mass, on a line of its own when the
                // mass has one, else beside it.
                let a = block.find("<mass").ok_or_else(err)?;
                let line = block[..a].rsplit('\n').next().unwrap_or("");
                if line.chars().all(char::is_whitespace) && block[..a].contains('\n') {
                    format!("{}{origin}\n{line}{}", &block[..a], &block[a..])
                } else {
                    format!("{}{origin}{}", &block[..a], &block[a..])
                }
            }
        };
        let new_block = replace(&new_block, "<inertia ", &inertia).ok_or_else(err)?;
        s.replace_range(start..end, &new_block);
    }
    // What is written must read back as URDF with the computed values.
    let robot = parse(&s, &format!("{p} (as rewritten)"))?;
    if let Some(m) = mismatches(&robot, &compute_robot(&robot, &p)?).first() {
        return Err(InertiaError::Rewrite {
            path: p,
            link: m.link.clone(),
        });
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    #![allow(
        clippy::unwrap_used,
        reason = "test code: a failure should stop the test"
    )]

    use super::*;

    fn urdf_file(text: &str) -> tempfile::NamedTempFile {
        let f = tempfile::Builder::new().suffix(".urdf").tempfile().unwrap();
        std::fs::write(f.path(), text).unwrap();
        f
    }

    fn one_link(inertial: &str, collisions: &str) -> String {
        format!(
            "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"l\">\n    {inertial}\n{collisions}  </link>\n</robot>\n"
        )
    }

    fn collision(xyz: &str, rpy: &str, size: &str) -> String {
        format!(
            "    <collision><origin xyz=\"{xyz}\" rpy=\"{rpy}\"/><geometry><box size=\"{size}\"/></geometry></collision>\n"
        )
    }

    const PLACEHOLDER: &str = "<inertial><mass value=\"2.0\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>";

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn a_box_gets_the_solid_cuboid_tensor_about_its_centre() {
        let f = urdf_file(&one_link(
            PLACEHOLDER,
            &collision("0.1 0 0", "0 0 0", "0.1 0.2 0.3"),
        ));
        let [i] = compute(f.path()).unwrap().try_into().unwrap();
        assert!(close(i.com[0], 0.1) && close(i.com[1], 0.0) && close(i.com[2], 0.0));
        let m = 2.0 / 12.0;
        let want = [
            m * (0.04 + 0.09),
            0.0,
            0.0,
            m * (0.01 + 0.09),
            0.0,
            m * (0.01 + 0.04),
        ];
        for (got, want) in i.inertia.iter().zip(want) {
            assert!(close(*got, want), "{:?}", i.inertia);
        }
    }

    #[test]
    fn a_box_turned_a_quarter_about_z_swaps_its_x_and_y_moments() {
        let straight = urdf_file(&one_link(
            PLACEHOLDER,
            &collision("0 0 0", "0 0 0", "0.1 0.2 0.3"),
        ));
        let turned = urdf_file(&one_link(
            PLACEHOLDER,
            &collision("0 0 0", "0 0 1.5707963267948966", "0.1 0.2 0.3"),
        ));
        let [a] = compute(straight.path()).unwrap().try_into().unwrap();
        let [b] = compute(turned.path()).unwrap().try_into().unwrap();
        assert!(close(a.inertia[0], b.inertia[3]), "{a:?} {b:?}");
        assert!(close(a.inertia[3], b.inertia[0]), "{a:?} {b:?}");
        assert!(close(a.inertia[5], b.inertia[5]), "{a:?} {b:?}");
        assert!(b.inertia[1].abs() < 1e-12, "{b:?}");
    }

    #[test]
    fn two_boxes_share_the_mass_by_volume_about_their_common_centre() {
        // A cube of side 0.2 at x = 0 and one of side 0.1 at x = 0.45: 8 to 1 by volume.
        let f = urdf_file(&one_link(
            PLACEHOLDER,
            &(collision("0 0 0", "0 0 0", "0.2 0.2 0.2")
                + &collision("0.45 0 0", "0 0 0", "0.1 0.1 0.1")),
        ));
        let [i] = compute(f.path()).unwrap().try_into().unwrap();
        let (m1, m2) = (2.0 * 8.0 / 9.0, 2.0 / 9.0);
        let com = m2 * 0.45 / 2.0;
        assert!(close(i.com[0], com), "{i:?}");
        // Parallel axes: about y, each cube's own moment plus m d^2.
        let iyy = m1 * 0.08 / 12.0 + m1 * com * com + m2 * 0.02 / 12.0 + m2 * (0.45 - com).powi(2);
        assert!(close(i.inertia[3], iyy), "{i:?}");
        assert!(
            close(i.inertia[0], m1 * 0.08 / 12.0 + m2 * 0.02 / 12.0),
            "{i:?}"
        );
    }

    #[test]
    fn rewriting_a_one_line_inertial_without_an_origin_gives_urdf_that_checks_clean() {
        let text = one_link(PLACEHOLDER, &collision("0 0.05 0", "0 0 0", "0.1 0.2 0.3"));
        let f = urdf_file(&text);
        assert!(!check(f.path()).unwrap().is_empty());
        let new = rewrite(f.path(), &text).unwrap();
        assert!(
            new.contains("<inertial><origin xyz=\"0 0.05 0\" rpy=\"0 0 0\"/><mass value=\"2.0\"/>"),
            "{new}"
        );
        // Only the inertial line changed.
        let changed: Vec<_> = text
            .lines()
            .zip(new.lines())
            .filter(|(a, b)| a != b)
            .collect();
        assert_eq!(changed.len(), 1, "{new}");
        assert_eq!(text.lines().count(), new.lines().count(), "{new}");
        std::fs::write(f.path(), &new).unwrap();
        assert_eq!(check(f.path()).unwrap(), vec![]);
        // Rewriting what was rewritten changes nothing.
        assert_eq!(rewrite(f.path(), &new).unwrap(), new);
    }

    #[test]
    fn rewriting_a_multi_line_inertial_without_an_origin_puts_it_on_its_own_line() {
        let inertial = "<inertial>\n      <mass value=\"2.0\"/>\n      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n    </inertial>";
        let text = one_link(inertial, &collision("0 0 0", "0 0 0", "0.1 0.2 0.3"));
        let f = urdf_file(&text);
        let new = rewrite(f.path(), &text).unwrap();
        assert!(
            new.contains("<inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"2.0\"/>"),
            "{new}"
        );
        std::fs::write(f.path(), &new).unwrap();
        assert_eq!(check(f.path()).unwrap(), vec![]);
    }

    #[test]
    fn a_rotated_inertial_frame_and_a_wrong_centre_are_reported() {
        let inertial = "<inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0.3\"/><mass value=\"2.0\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>";
        let f = urdf_file(&one_link(
            inertial,
            &collision("0.2 0 0", "0 0 0", "0.1 0.1 0.1"),
        ));
        let what: Vec<String> = check(f.path())
            .unwrap()
            .into_iter()
            .map(|m| m.what)
            .collect();
        assert!(what.iter().any(|w| w.contains("rotated")), "{what:?}");
        assert!(
            what.iter().any(|w| w.starts_with("centre of mass x is 0")),
            "{what:?}"
        );
        assert!(what.iter().any(|w| w.starts_with("ixx is 1")), "{what:?}");
    }

    #[test]
    fn the_triangle_inequality_is_checked_on_the_principal_moments() {
        assert!(triangle_holds(&[0.2, 0.0, 0.0, 0.3, 0.0, 0.4]));
        // MuJoCo's rejection of the drawer before its tensor was computed.
        assert!(!triangle_holds(&[0.01, 0.0, 0.0, 0.02, 0.0, 0.04]));
    }
}
