//! Writing the IR as RRASM text: data definitions for parameters, globals,
//! named variables and vector constants; registers for temporaries, reused
//! once a temporary is dead; blocks as the VM's block instructions.

use crate::ir::{ConstVal, Node, Unit, VarId, VarKind};
use rrasm::{Class, Opcode};
use std::collections::HashMap;
use std::fmt::Write;

/// Operand text per variable.
struct Names {
    text: HashMap<VarId, String>,
}

pub fn emit(unit: &Unit) -> String {
    let regs = allocate(unit);
    let mut names = Names {
        text: HashMap::new(),
    };
    let mut data = String::new();
    // Parameters whose default is a single constant get it as a literal.
    let mut literal_defaults: HashMap<VarId, String> = HashMap::new();
    let mut routines = Vec::new();
    for r in &unit.routines {
        if let Some(p) = r.param {
            if let Some(lit) = constant_default(unit, p, &r.body) {
                literal_defaults.insert(p, lit);
                continue;
            }
        }
        routines.push(r);
    }
    let width = unit
        .vars
        .iter()
        .map(|v| v.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut line = |name: &str, scope: &str, detail: &str, v: &crate::ir::Var, value: &str| {
        let ty = match v.ty.array {
            Some(n) => format!("array {n} {}", v.ty.base.storage()),
            None => v.ty.base.storage().name().to_string(),
        };
        let _ = writeln!(
            data,
            "    {name:width$} {scope:9} {detail:8} {ty}{}{value}",
            if value.is_empty() { "" } else { " " }
        );
    };
    for &p in &unit.params {
        let v = unit.var(p);
        let detail = if v.varying { "varying" } else { "uniform" };
        line(
            &v.name,
            "parameter",
            detail,
            v,
            literal_defaults.get(&p).map_or("", String::as_str),
        );
        names.text.insert(p, v.name.clone());
    }
    let used = used_vars(&routines);
    let mut konst = 0;
    for (i, v) in unit.vars.iter().enumerate() {
        let id = i as VarId;
        match v.kind {
            VarKind::Global(_) => {
                if used.contains(&id) {
                    line(
                        &v.name,
                        "global",
                        if v.varying { "varying" } else { "uniform" },
                        v,
                        "",
                    );
                    names.text.insert(id, v.name.clone());
                }
            }
            VarKind::Local => {
                line(
                    &v.name,
                    "temporary",
                    if v.varying { "varying" } else { "uniform" },
                    v,
                    "",
                );
                names.text.insert(id, v.name.clone());
            }
            VarKind::Const => match &v.value {
                Some(ConstVal::Floats(f)) if f.len() == 1 && v.ty.array.is_none() => {
                    names.text.insert(id, rrasm::format_number(f[0]));
                }
                Some(ConstVal::Strings(s)) if s.len() == 1 && v.ty.array.is_none() => {
                    names.text.insert(id, rrasm::quote_string(&s[0]));
                }
                Some(value) if used.contains(&id) => {
                    let name = format!("_@K{konst}");
                    konst += 1;
                    line(&name, "temporary", "constant", v, &value_text(value));
                    names.text.insert(id, name);
                }
                Some(_) => {}
                None => {}
            },
            VarKind::Temp => {
                if let Some(r) = regs.get(&id) {
                    names.text.insert(id, r.clone());
                }
            }
            VarKind::Param => {}
        }
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "; {} shader `{}`, compiled from RSL by rslc",
        unit.shader_type, unit.name
    );
    out.push_str(".data\n");
    out.push_str(&data);
    let _ = writeln!(out, ".code\n{}", unit.shader_type);
    for r in routines {
        match r.param {
            Some(p) => {
                let _ = writeln!(out, "__defparam_{}:", unit.var(p).name);
            }
            None => out.push_str("__main:\n"),
        }
        block(&mut out, &names, &r.body, 1);
        out.push_str("    ret\n");
    }
    out
}

fn value_text(v: &ConstVal) -> String {
    match v {
        ConstVal::Floats(f) => f
            .iter()
            .map(|x| rrasm::format_number(*x))
            .collect::<Vec<_>>()
            .join(" "),
        ConstVal::Strings(s) => s
            .iter()
            .map(|x| rrasm::quote_string(x))
            .collect::<Vec<_>>()
            .join(" "),
    }
}

/// A parameter's default routine that only stores constants, as a literal.
fn constant_default(unit: &Unit, p: VarId, body: &[Node]) -> Option<String> {
    let var = unit.var(p);
    match (body, var.ty.array) {
        (
            [Node::Op {
                op: Opcode::Mov,
                args,
                ..
            }],
            None,
        ) if args[0] == p => {
            let src = unit.var(args[1]);
            (src.kind == VarKind::Const)
                .then(|| src.value.as_ref().map(value_text))
                .flatten()
        }
        (nodes, Some(n)) if nodes.len() == n => {
            let mut parts = vec![String::new(); n];
            for node in nodes {
                let Node::Op {
                    op: Opcode::Aset,
                    args,
                    ..
                } = node
                else {
                    return None;
                };
                let (idx, val) = (unit.var(args[1]), unit.var(args[2]));
                if args[0] != p || idx.kind != VarKind::Const || val.kind != VarKind::Const {
                    return None;
                }
                let Some(ConstVal::Floats(i)) = &idx.value else {
                    return None;
                };
                let k = i[0] as usize;
                parts[k] = val.value.as_ref().map(value_text)?;
            }
            parts.iter().all(|s| !s.is_empty()).then(|| parts.join(" "))
        }
        _ => None,
    }
}

/// Every variable the routines mention.
fn used_vars(routines: &[&crate::ir::Routine]) -> std::collections::HashSet<VarId> {
    let mut used = std::collections::HashSet::new();
    for r in routines {
        crate::ir::walk(&r.body, &mut |n| match n {
            Node::Op { args, .. } | Node::Light { args, .. } => used.extend(args.iter().copied()),
            Node::If { cond, .. } => {
                used.insert(*cond);
            }
            Node::Loop { test: Some(t), .. } => {
                used.insert(*t);
            }
            _ => {}
        });
    }
    used
}

fn block(out: &mut String, names: &Names, nodes: &[Node], depth: usize) {
    let pad = "    ".repeat(depth);
    let name = |v: &VarId| {
        names
            .text
            .get(v)
            .cloned()
            .unwrap_or_else(|| format!("?{v}"))
    };
    // One instruction line: `op[.suffix] operand...`.
    let instruction = |out: &mut String, pad: &str, op: Opcode, suffix: &str, args: &[VarId]| {
        let _ = write!(out, "{pad}{}", rrasm::ops::info(op).name);
        if !suffix.is_empty() {
            let _ = write!(out, ".{suffix}");
        }
        for a in args {
            let _ = write!(out, " {}", name(a));
        }
        out.push('\n');
    };
    for n in nodes {
        match n {
            Node::Op {
                op, suffix, args, ..
            } => {
                instruction(out, &pad, *op, suffix, args);
            }
            Node::If {
                cond, then, other, ..
            } => {
                let _ = writeln!(out, "{pad}iftrue.b {}", name(cond));
                block(out, names, then, depth + 1);
                if !other.is_empty() {
                    let _ = writeln!(out, "{pad}orelse");
                    block(out, names, other, depth + 1);
                }
                let _ = writeln!(out, "{pad}funcopend");
            }
            Node::Loop {
                cond,
                test,
                body,
                step,
                ..
            } => {
                let _ = writeln!(out, "{pad}loop");
                block(out, names, cond, depth + 1);
                if let Some(t) = test {
                    let _ = writeln!(out, "{pad}    while.b {}", name(t));
                }
                block(out, names, body, depth + 1);
                if !step.is_empty() {
                    let _ = writeln!(out, "{pad}loopnext");
                    block(out, names, step, depth + 1);
                }
                let _ = writeln!(out, "{pad}loopend");
            }
            Node::Break(k, _) | Node::Continue(k, _) => {
                let word = if matches!(n, Node::Break(..)) {
                    "break"
                } else {
                    "continue"
                };
                if *k == 1 {
                    let _ = writeln!(out, "{pad}{word}");
                } else {
                    let _ = writeln!(out, "{pad}{word} {k}");
                }
            }
            Node::Light {
                op,
                suffix,
                args,
                body,
                ..
            } => {
                instruction(out, &pad, *op, suffix, args);
                block(out, names, body, depth + 1);
                let _ = writeln!(out, "{pad}funcopend");
            }
        }
    }
}

/// Register allocation: each temporary lives from its first to its last
/// appearance in program order (stretched over any loop it crosses);
/// registers of the same class and detail are reused once free.
fn allocate(unit: &Unit) -> HashMap<VarId, String> {
    let mut first: HashMap<VarId, usize> = HashMap::new();
    let mut last: HashMap<VarId, usize> = HashMap::new();
    let mut loops: Vec<(usize, usize)> = Vec::new();
    let mut pos = 0usize;
    fn visit(
        nodes: &[Node],
        pos: &mut usize,
        first: &mut HashMap<VarId, usize>,
        last: &mut HashMap<VarId, usize>,
        loops: &mut Vec<(usize, usize)>,
    ) {
        let touch = |v: VarId,
                     p: usize,
                     first: &mut HashMap<VarId, usize>,
                     last: &mut HashMap<VarId, usize>| {
            first.entry(v).or_insert(p);
            last.insert(v, p);
        };
        for n in nodes {
            *pos += 1;
            match n {
                Node::Op { args, .. } | Node::Light { args, .. } => {
                    for a in args {
                        touch(*a, *pos, first, last);
                    }
                }
                Node::If { cond, .. } => touch(*cond, *pos, first, last),
                Node::Loop { test: Some(t), .. } => touch(*t, *pos, first, last),
                _ => {}
            }
            match n {
                Node::If { then, other, .. } => {
                    visit(then, pos, first, last, loops);
                    visit(other, pos, first, last, loops);
                }
                Node::Loop {
                    cond,
                    body,
                    step,
                    test,
                    ..
                } => {
                    let start = *pos;
                    visit(cond, pos, first, last, loops);
                    if let Some(t) = test {
                        touch(*t, *pos, first, last);
                    }
                    visit(body, pos, first, last, loops);
                    visit(step, pos, first, last, loops);
                    *pos += 1;
                    loops.push((start, *pos));
                }
                Node::Light { body, .. } => {
                    let start = *pos;
                    visit(body, pos, first, last, loops);
                    *pos += 1;
                    // A lighting block repeats per light, like a loop.
                    loops.push((start, *pos));
                }
                _ => {}
            }
        }
    }
    for r in &unit.routines {
        visit(&r.body, &mut pos, &mut first, &mut last, &mut loops);
        pos += 1;
    }
    let mut temps: Vec<(VarId, usize, usize)> = first
        .iter()
        .filter(|(v, _)| unit.var(**v).kind == VarKind::Temp)
        .map(|(v, f)| (*v, *f, last[v]))
        .collect();
    // A lifetime that crosses a loop's boundary must cover the whole loop
    // (its value is needed again on the next iteration).
    for t in &mut temps {
        loop {
            let mut grown = false;
            for &(ls, le) in &loops {
                let overlaps = t.1 < le && t.2 > ls;
                let inside = t.1 > ls && t.2 < le;
                if overlaps && !inside && (t.1 > ls || t.2 < le) {
                    t.1 = t.1.min(ls);
                    t.2 = t.2.max(le);
                    grown = true;
                }
            }
            if !grown {
                break;
            }
        }
    }
    temps.sort_by_key(|t| (t.1, t.0));
    let mut free: HashMap<(Class, bool), Vec<u32>> = HashMap::new();
    let mut next: HashMap<(Class, bool), u32> = HashMap::new();
    let mut active: Vec<(usize, (Class, bool), u32)> = Vec::new();
    let mut out = HashMap::new();
    for (v, start, end) in temps {
        active.retain(|&(e, key, r)| {
            if e < start {
                free.entry(key).or_default().push(r);
                false
            } else {
                true
            }
        });
        let var = unit.var(v);
        let class = var.ty.base.class();
        let uniform = !var.varying || class == Class::X;
        let key = (class, uniform);
        let r = free.get_mut(&key).and_then(|f| {
            f.sort_unstable_by(|a, b| b.cmp(a));
            f.pop()
        });
        let r = r.unwrap_or_else(|| {
            let n = next.entry(key).or_insert(0);
            *n += 1;
            *n - 1
        });
        active.push((end, key, r));
        out.insert(
            v,
            format!("${}{}{r}", class.letter(), if uniform { "u" } else { "" }),
        );
    }
    out
}
