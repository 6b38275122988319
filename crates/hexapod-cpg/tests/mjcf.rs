//! The MJCF export: the document is well-formed XML, holds every body once with the tree's
//! nesting, and carries the model's numbers exactly (mass properties, placements, axes, joint
//! springs, gravity, timestep). The dynamics of the exported model are checked against MuJoCo
//! itself in `bench/peers/mujoco/`.

use std::collections::BTreeMap;

use hexapod_cpg::{
    Base, Body, Error, Hexapod, JointKind, JointSpring, LegConcept, Multibody, RigidInertia,
    mjcf_body_name, mjcf_joint_name,
};
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

/// An element of a parsed XML document.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: BTreeMap<String, String>,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, key: &str) -> &str {
        self.attrs
            .get(key)
            .unwrap_or_else(|| panic!("<{}> lacks {key}", self.name))
    }
    fn nums(&self, key: &str) -> Vec<f64> {
        self.attr(key)
            .split_whitespace()
            .map(|t| {
                t.parse()
                    .unwrap_or_else(|_| panic!("{key}: bad number {t}"))
            })
            .collect()
    }
    fn child(&self, name: &str) -> &Element {
        let found: Vec<&Element> = self.children.iter().filter(|c| c.name == name).collect();
        assert_eq!(found.len(), 1, "<{}> must have one <{name}>", self.name);
        found[0]
    }
    fn walk<'a>(
        &'a self,
        parent: Option<&'a Element>,
        f: &mut dyn FnMut(&'a Element, Option<&'a Element>),
    ) {
        f(self, parent);
        for c in &self.children {
            c.walk(Some(self), f);
        }
    }
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | ':')
}

/// Unescape attribute text; only the five predefined entities are allowed, and no raw `<`.
fn unescape(s: &str) -> Result<String, String> {
    if s.contains('<') {
        return Err(format!("raw < in attribute value {s:?}"));
    }
    let mut out = String::new();
    let mut rest = s;
    while let Some(k) = rest.find('&') {
        out.push_str(&rest[..k]);
        let end = rest[k..].find(';').ok_or("unterminated entity")? + k;
        out.push(match &rest[k + 1..end] {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            e => return Err(format!("unknown entity &{e};")),
        });
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// A minimal well-formedness parser for the subset MJCF export writes (elements, quoted
/// attributes, whitespace between elements; no text content, comments, CDATA or DTD): one root
/// element, every tag closed in order, attribute names unique per element.
fn parse(doc: &str) -> Result<Element, String> {
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let mut rest = doc;
    loop {
        let trimmed = rest.trim_start();
        if trimmed.is_empty() {
            break;
        }
        if !trimmed.starts_with('<') {
            return Err(format!(
                "text outside tags: {:?}",
                &trimmed[..trimmed.len().min(20)]
            ));
        }
        if root.is_some() {
            return Err("content after the root element".into());
        }
        let end = trimmed.find('>').ok_or("unterminated tag")?;
        let tag = &trimmed[1..end];
        rest = &trimmed[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or("closing tag without an open element")?;
            if open.name != name.trim_end() {
                return Err(format!("</{name}> closes <{}>", open.name));
            }
            match stack.last_mut() {
                Some(p) => p.children.push(open),
                None => root = Some(open),
            }
            continue;
        }
        let (body, empty) = match tag.strip_suffix('/') {
            Some(b) => (b, true),
            None => (tag, false),
        };
        let name_len = body.find(|c: char| !is_name_char(c)).unwrap_or(body.len());
        let name = &body[..name_len];
        if name.is_empty() || !name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
            return Err(format!("bad element name in <{tag}>"));
        }
        let mut el = Element {
            name: name.to_owned(),
            attrs: BTreeMap::new(),
            children: Vec::new(),
        };
        let mut a = &body[name_len..];
        loop {
            let t = a.trim_start();
            if t.is_empty() {
                break;
            }
            if t.len() == a.len() {
                return Err(format!(
                    "attributes of <{name}> not separated by whitespace"
                ));
            }
            let eq = t
                .find('=')
                .ok_or_else(|| format!("attribute without value in <{name}>"))?;
            let key = &t[..eq];
            if key.is_empty() || !key.chars().all(is_name_char) {
                return Err(format!("bad attribute name {key:?} in <{name}>"));
            }
            let v = t[eq + 1..]
                .strip_prefix('"')
                .ok_or_else(|| format!("unquoted attribute {key} in <{name}>"))?;
            let close = v.find('"').ok_or("unterminated attribute value")?;
            if el
                .attrs
                .insert(key.to_owned(), unescape(&v[..close])?)
                .is_some()
            {
                return Err(format!("duplicate attribute {key} in <{name}>"));
            }
            a = &v[close + 1..];
        }
        if empty {
            match stack.last_mut() {
                Some(p) => p.children.push(el),
                None => root = Some(el),
            }
        } else {
            stack.push(el);
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed <{}>", stack[stack.len() - 1].name));
    }
    root.ok_or_else(|| "no root element".into())
}

fn hexapod(concept: LegConcept) -> Hexapod {
    Hexapod::preset(concept).unwrap()
}

/// A fixed-base tree with two branches, rotated frames, an oblique prismatic joint and springs.
fn fixed_tree() -> Multibody {
    let link = |parent, kind, axis: Vector3<f64>, e: f64| Body {
        parent,
        kind,
        axis: Unit::new_normalize(axis),
        placement: Isometry3::from_parts(
            Translation3::new(0.1 * e, -0.05, 0.02),
            UnitQuaternion::from_euler_angles(0.1 * e, -0.2, 0.3),
        ),
        inertia: RigidInertia::new(
            0.2 * e,
            Vector3::new(0.01, -0.02, -0.05),
            Matrix3::new(3e-4, 1e-5, 0.0, 1e-5, 3.5e-4, -2e-5, 0.0, -2e-5, 2e-4),
        )
        .unwrap(),
        spring: JointSpring::new(0.5 * e, 0.01, 0.1).unwrap(),
    };
    Multibody::new(
        Base::Fixed,
        vec![
            link(0, JointKind::Revolute, Vector3::z(), 1.0),
            link(1, JointKind::Prismatic, Vector3::new(1.0, 0.2, -0.3), 2.0),
            link(0, JointKind::Revolute, Vector3::y(), 3.0),
            link(1, JointKind::Revolute, Vector3::x(), 4.0),
        ],
        Vector3::new(0.0, 0.0, -hexapod_cpg::STANDARD_GRAVITY),
    )
    .unwrap()
}

fn models() -> Vec<(String, Multibody)> {
    let mut v: Vec<(String, Multibody)> = LegConcept::ALL
        .iter()
        .map(|&c| {
            (
                format!("concept {}", c.number()),
                hexapod(c).multibody().clone(),
            )
        })
        .collect();
    v.push(("fixed tree".into(), fixed_tree()));
    v
}

/// Check the whole document against the model; returns the sum of the exported masses.
fn check_document(mb: &Multibody, doc: &str, timestep: f64) -> f64 {
    let root = parse(doc).unwrap_or_else(|e| panic!("not well-formed: {e}\n{doc}"));
    assert_eq!(root.name, "mujoco");
    let option = root.child("option");
    assert_eq!(option.nums("timestep"), vec![timestep]);
    assert_eq!(option.nums("gravity"), mb.gravity().as_slice().to_vec());
    let world = root.child("worldbody");
    // every body once, nested under its parent
    let mut seen: BTreeMap<String, (&Element, String)> = BTreeMap::new();
    let mut total = 0.0;
    world.walk(None, &mut |el, parent| {
        if el.name == "body" {
            let name = el.attr("name").to_owned();
            let parent_name = parent.map_or("", |p| p.attrs.get("name").map_or("", |s| s.as_str()));
            let prev = seen.insert(name.clone(), (el, parent_name.to_owned()));
            assert!(prev.is_none(), "body {name} appears twice");
            total += el.child("inertial").nums("mass")[0];
        }
        assert!(
            !matches!(el.name.as_str(), "geom" | "site" | "actuator"),
            "no geoms or actuators are exported"
        );
    });
    let n = mb.bodies().len();
    assert_eq!(seen.len(), n + usize::from(mb.is_floating()));
    let exact = |el: &Element, r: &RigidInertia| {
        let i = el.child("inertial");
        assert_eq!(i.nums("mass"), vec![r.mass]);
        assert_eq!(i.nums("pos"), r.com.as_slice().to_vec());
        let c = &r.inertia_com;
        let full = [
            c[(0, 0)],
            c[(1, 1)],
            c[(2, 2)],
            c[(0, 1)],
            c[(0, 2)],
            c[(1, 2)],
        ];
        assert_eq!(i.nums("fullinertia"), full.to_vec());
    };
    if let Base::Floating(r) = mb.base() {
        let (el, parent) = &seen[&mjcf_body_name(0)];
        assert_eq!(parent, "", "the base is a child of the world");
        let free = el.child("freejoint");
        assert_eq!(free.attr("name"), mjcf_joint_name(0));
        exact(el, r);
    }
    for (k, b) in mb.bodies().iter().enumerate() {
        let i = k + 1;
        let (el, parent) = &seen[&mjcf_body_name(i)];
        let expected_parent = if b.parent == 0 && !mb.is_floating() {
            String::new()
        } else {
            mjcf_body_name(b.parent)
        };
        assert_eq!(parent, &expected_parent, "body {i} nests under its parent");
        let t = b.placement.translation.vector;
        let q = b.placement.rotation;
        assert_eq!(el.nums("pos"), t.as_slice().to_vec());
        assert_eq!(
            el.nums("quat"),
            vec![q.w, q.i, q.j, q.k],
            "quaternion w first"
        );
        exact(el, &b.inertia);
        let j = el.child("joint");
        assert_eq!(j.attr("name"), mjcf_joint_name(i));
        let kind = match b.kind {
            JointKind::Revolute => "hinge",
            JointKind::Prismatic => "slide",
        };
        assert_eq!(j.attr("type"), kind);
        assert_eq!(j.nums("pos"), vec![0.0; 3]);
        assert_eq!(j.nums("axis"), b.axis.as_slice().to_vec());
        assert_eq!(j.nums("stiffness"), vec![b.spring.stiffness]);
        assert_eq!(j.nums("springref"), vec![b.spring.rest]);
        assert_eq!(j.nums("damping"), vec![b.spring.damping]);
        assert_eq!(j.nums("armature"), vec![0.0]);
        assert_eq!(j.nums("frictionloss"), vec![0.0]);
        assert_eq!(j.attr("limited"), "false");
    }
    total
}

#[test]
fn documents_are_well_formed_and_carry_every_body_exactly() {
    for (name, mb) in models() {
        let doc = mb.to_mjcf(&name, 0.001).unwrap();
        let total = check_document(&mb, &doc, 0.001);
        // the exported masses are the model's bitwise (checked above); their sum differs from
        // `total_mass` only by the summation order: a few ulps of the total
        let tol = 1e-13 * mb.total_mass();
        assert!(
            (total - mb.total_mass()).abs() <= tol,
            "{name}: masses sum to {total}, model {}",
            mb.total_mass()
        );
    }
}

#[test]
fn hexapod_document_names_the_concept_and_sums_to_its_mass() {
    for concept in LegConcept::ALL {
        let hex = hexapod(concept);
        let doc = hex.to_mjcf(0.002).unwrap();
        let root = parse(&doc).unwrap();
        assert_eq!(
            root.attr("model"),
            format!("hexapod concept {}", concept.number())
        );
        let total = check_document(hex.multibody(), &doc, 0.002);
        // summation order only (see above)
        assert!((total - hex.mass()).abs() <= 1e-13 * hex.mass());
        let free = doc.matches("<freejoint").count();
        assert_eq!(free, 1, "one free joint, the floating base");
    }
}

#[test]
fn model_name_is_escaped_and_bad_timesteps_are_rejected() {
    let mb = fixed_tree();
    let doc = mb.to_mjcf("a<b & \"c\"", 0.01).unwrap();
    assert_eq!(parse(&doc).unwrap().attr("model"), "a<b & \"c\"");
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = mb.to_mjcf("m", dt).unwrap_err();
        assert!(
            matches!(e, Error::NonPositive { .. } | Error::NonFinite { .. }),
            "{e}"
        );
    }
}

#[test]
fn the_parser_rejects_malformed_documents() {
    for bad in [
        "<a><b></a></b>",
        "<a x=\"1\" x=\"2\"/>",
        "<a x=1/>",
        "<a x=\"&foo;\"/>",
        "<a>text</a>",
        "<a/><b/>",
        "<a>",
        "<a x=\"1\"y=\"2\"/>",
    ] {
        assert!(parse(bad).is_err(), "accepted {bad}");
    }
    assert!(parse("<a x=\"&lt;\"><b/></a>").is_ok());
}
