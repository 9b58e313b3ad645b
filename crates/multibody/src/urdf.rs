//! URDF import (via `urdf-rs`): revolute, continuous, prismatic and fixed joints, joint origins
//! (xyz, rpy) and axes, link inertials (origin, mass, inertia). Floating, planar and spherical
//! joints are rejected. Errors name the file, which `urdf-rs` errors do not.
//!
//! The root link becomes a body fixed to the world at the identity, so its mass counts when the
//! imported tree is mounted on a moving body with [`crate::ModelBuilder::attach`]. Bodies are
//! named after links, coordinates after joints, in depth-first order of the file's joints.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{Error, Result};
use crate::model::{BodyId, BodyInertia, JointKind, Model, ModelBuilder, WORLD};
use crate::spatial::Se3;
use crate::urdf_check;

/// Reads a URDF file into a fixed-base [`Model`] with gravity (0, 0, −9.81) m/s².
pub fn model_from_urdf_file(path: impl AsRef<Path>) -> Result<Model> {
    let path = path.as_ref();
    let err = |message: String| Error::Urdf {
        file: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| err(e.to_string()))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        err(format!(
            "not UTF-8 text: invalid byte 0x{:02x} at byte offset {at} (line {line})",
            e.as_bytes()[at]
        ))
    })?;
    model_from_urdf_str(&text, path)
}

/// Parses URDF text into a fixed-base [`Model`]; `source` names the text in errors.
pub fn model_from_urdf_str(text: &str, source: impl AsRef<Path>) -> Result<Model> {
    let file: PathBuf = source.as_ref().to_path_buf();
    let err = |message: String| Error::Urdf {
        file: file.clone(),
        message,
    };
    urdf_check::nesting(text).map_err(err)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| err(e.to_string()))?;
    urdf_check::unique_names(&robot).map_err(err)?;
    for link in &robot.links {
        urdf_check::inertial(link).map_err(err)?;
    }
    for joint in &robot.joints {
        urdf_check::limits(joint).map_err(err)?;
    }
    let mut builder = ModelBuilder::new();
    import(&robot, &mut builder).map_err(|e| match e {
        Error::Urdf { message, .. } => err(message),
        other => err(other.to_string()),
    })?;
    Ok(builder.build())
}

fn link_inertia(link: &urdf_rs::Link) -> BodyInertia {
    let i = &link.inertial.inertia;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let o = &link.inertial.origin;
    let r = Rotation3::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]);
    let r = r.matrix();
    BodyInertia::new(
        link.inertial.mass.value,
        Vector3::from(o.xyz.0),
        r * tensor * r.transpose(),
    )
}

fn import(robot: &urdf_rs::Robot, builder: &mut ModelBuilder) -> Result<()> {
    let msg = |m: String| Error::Urdf {
        file: PathBuf::new(),
        message: m,
    };
    let link_index = |name: &str| {
        robot
            .links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| msg(format!("joint refers to unknown link `{name}`")))
    };
    let mut has_parent = vec![false; robot.links.len()];
    for j in &robot.joints {
        link_index(&j.parent.link)?;
        let c = link_index(&j.child.link)?;
        if has_parent[c] {
            return Err(msg(format!(
                "link `{}` is the child of two joints",
                j.child.link
            )));
        }
        has_parent[c] = true;
    }
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&i| !has_parent[i]).collect();
    let [root] = roots[..] else {
        return Err(msg(format!(
            "expected exactly one root link, found {}",
            roots.len()
        )));
    };
    let root_link = &robot.links[root];
    let root_id = builder.push(
        &root_link.name,
        &root_link.name,
        WORLD,
        Se3::identity(),
        JointKind::Fixed,
        link_inertia(root_link),
    )?;
    // Depth-first preorder, children in file order; bodies get their ids when popped, so a
    // subtree's bodies are consecutive. Each link is visited once (it has at most one parent).
    let child_joints = |link: usize| {
        let name = &robot.links[link].name;
        robot
            .joints
            .iter()
            .enumerate()
            .filter(move |(_, j)| &j.parent.link == name)
            .map(|(k, _)| k)
            .rev()
    };
    let mut stack: Vec<(usize, BodyId)> = child_joints(root).map(|k| (k, root_id)).collect();
    let mut visited = 1;
    while let Some((k, parent_id)) = stack.pop() {
        let j = &robot.joints[k];
        let c = link_index(&j.child.link)?;
        let axis = Vector3::from(j.axis.xyz.0);
        let unit = || {
            nalgebra::Unit::try_new(axis, 1e-12)
                .ok_or_else(|| msg(format!("joint `{}`: zero axis", j.name)))
        };
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                JointKind::Revolute { axis: unit()? }
            }
            urdf_rs::JointType::Prismatic => JointKind::Prismatic { axis: unit()? },
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => {
                return Err(msg(format!(
                    "joint `{}`: unsupported joint type {other:?}",
                    j.name
                )));
            }
        };
        let placement = Se3::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
        let child = &robot.links[c];
        let cid = builder.push(
            &child.name,
            &j.name,
            parent_id,
            placement,
            kind,
            link_inertia(child),
        )?;
        visited += 1;
        stack.extend(child_joints(c).map(|k| (k, cid)));
    }
    if visited != robot.links.len() {
        return Err(msg(
            "the joints do not connect all links into one tree".to_owned()
        ));
    }
    Ok(())
}
