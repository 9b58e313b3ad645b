//! Checks of URDF input that `urdf-rs` does not make: the nesting depth of the XML (its reader
//! recurses once per level, so a file nested 100 000 deep would overflow the stack), unique
//! link and joint names, physical inertials (mass ≥ 0, principal moments ≥ 0 obeying the
//! triangle inequality) and joint limits with lower ≤ upper.

use nalgebra::{Matrix3, SymmetricEigen};

/// The deepest element nesting a URDF file may have; real files need 4 or 5 levels.
pub const MAX_NESTING: usize = 64;

/// Refuses text whose elements nest deeper than [`MAX_NESTING`], naming the line; comments,
/// processing instructions, declarations and CDATA do not count as elements.
pub(crate) fn nesting(text: &str) -> Result<(), String> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(k) = text[i..].find('<') {
        let start = i + k;
        let rest = &text[start..];
        let skip_to = |end: &str| rest.find(end).map_or(text.len(), |e| start + e + end.len());
        if rest.starts_with("<!--") {
            i = skip_to("-->");
            continue;
        }
        if rest.starts_with("<![CDATA[") {
            i = skip_to("]]>");
            continue;
        }
        if rest.starts_with("<?") {
            i = skip_to("?>");
            continue;
        }
        if rest.starts_with("<!") {
            i = skip_to(">");
            continue;
        }
        // the end of the tag, outside quoted attribute values
        let mut j = start + 1;
        let mut quote = None;
        while j < bytes.len() {
            match (quote, bytes[j]) {
                (None, b'"' | b'\'') => quote = Some(bytes[j]),
                (Some(q), c) if c == q => quote = None,
                (None, b'>') => break,
                _ => {}
            }
            j += 1;
        }
        if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
        } else if j >= bytes.len() || bytes[j - 1] != b'/' {
            depth += 1;
            if depth > MAX_NESTING {
                let line = text[..start].matches('\n').count() + 1;
                return Err(format!(
                    "elements nested deeper than {MAX_NESTING} levels (line {line}); a URDF file needs about 5"
                ));
            }
        }
        i = (j + 1).min(text.len());
    }
    Ok(())
}

/// Refuses repeated link or joint names.
pub(crate) fn unique_names(robot: &urdf_rs::Robot) -> Result<(), String> {
    let first_repeat = |names: Vec<&str>| {
        names
            .iter()
            .enumerate()
            .find(|(i, n)| names[..*i].contains(n))
            .map(|(_, n)| n.to_string())
    };
    if let Some(n) = first_repeat(robot.links.iter().map(|l| l.name.as_str()).collect()) {
        return Err(format!("duplicate link `{n}`: link names must be unique"));
    }
    if let Some(n) = first_repeat(robot.joints.iter().map(|j| j.name.as_str()).collect()) {
        return Err(format!("duplicate joint `{n}`: joint names must be unique"));
    }
    Ok(())
}

/// Refuses an inertial no rigid body has: mass negative or not finite, a non-finite tensor,
/// a negative principal moment, or principal moments a, b, c with a + b < c (the triangle
/// inequality every mass distribution obeys), up to rounding.
pub(crate) fn inertial(link: &urdf_rs::Link) -> Result<(), String> {
    let name = &link.name;
    let mass = link.inertial.mass.value;
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(format!(
            "link `{name}`: mass {mass:?} must be finite and ≥ 0"
        ));
    }
    let i = &link.inertial.inertia;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    if tensor.iter().any(|x| !x.is_finite()) {
        return Err(format!("link `{name}`: inertia entries must be finite"));
    }
    let mut m = SymmetricEigen::new(tensor).eigenvalues;
    m.as_mut_slice().sort_by(f64::total_cmp);
    let tol = 1e-9 * m.iter().map(|x| x.abs()).sum::<f64>();
    if m[0] < -tol {
        return Err(format!(
            "link `{name}`: inertia has a negative principal moment {:.6e}",
            m[0]
        ));
    }
    if m[0] + m[1] < m[2] - tol {
        return Err(format!(
            "link `{name}`: principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality (the two smaller must sum to at least the largest)",
            m[0], m[1], m[2]
        ));
    }
    Ok(())
}

/// Refuses a revolute or prismatic joint whose lower limit exceeds its upper one.
pub(crate) fn limits(joint: &urdf_rs::Joint) -> Result<(), String> {
    let l = &joint.limit;
    let limited = matches!(
        joint.joint_type,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
    );
    let ordered = matches!(
        l.lower.partial_cmp(&l.upper),
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    );
    if limited && !ordered {
        return Err(format!(
            "joint `{}`: limit lower = {:?} exceeds upper = {:?}",
            joint.name, l.lower, l.upper
        ));
    }
    Ok(())
}
