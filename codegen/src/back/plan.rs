//! The evaluation plan: everything the emitter writes, decided before a token is written.
//!
//! [`Plan::new`] converts the derived equations into one shared [`Graph`], chooses the form
//! `inverse_dynamics` is evaluated from ([`InverseDynamicsForm`]), finds the parameter-only
//! operations worth hoisting into the derived parameters and names them, lists every function's
//! body ([`Listing`]) and counts its operations.

use std::collections::{BTreeMap, BTreeSet};

use rustc_hash::FxHashMap as HashMap;

use crate::back::graph::{expanded_count, Graph, Op, OpId, OperationCount};
use crate::back::listing::{numbered_as, Hoisted, Listing, ParametersOnly};
use crate::back::names::{describe, Namer};
use crate::ir::expression::Id;
use crate::mechanics::Equations;

/// Which form of the generalized forces `inverse_dynamics` is emitted from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum InverseDynamicsForm {
    /// Whichever evaluates in fewer operations: Kane's for chains of bodies, Lagrange's for the
    /// smallest models, where its cancellations matter more.
    #[default]
    Cheaper,
    /// Kane's structured form over the model's frames.
    Kane,
    /// Lagrange's expanded polynomials.
    Lagrange,
}

/// Choices of the back end.
#[derive(Clone, Copy, Debug, Default)]
pub struct Settings {
    pub inverse_dynamics: InverseDynamicsForm,
}

/// What a generated function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector,
    /// The upper triangle's entries, row by row.
    SymmetricMatrix,
}

/// Which state arguments a generated function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Order {
    Positions,
    Velocities,
    Accelerations,
}

/// Operation counts of one generated function.
#[derive(Clone, Debug)]
pub struct FunctionStatistics {
    pub name: String,
    /// Per evaluation, after elimination and hoisting.
    pub emitted: OperationCount,
    /// The same outputs written out as expanded trees.
    pub expanded: OperationCount,
}

/// One generated function.
pub struct FunctionPlan {
    pub name: &'static str,
    pub doc: &'static str,
    pub order: Order,
    pub shape: Shape,
    /// One label per output (`generalized_force_gamma`, `mass_gamma_alpha`).
    pub labels: Vec<String>,
    pub listing: Listing,
    /// Whether the body reads a derived parameter or a parameter.
    pub reads_parameters: bool,
    pub statistics: FunctionStatistics,
}

/// The derived parameters: parameter-only operations computed once per parameter set.
pub struct DerivedPlan {
    /// Each hoisted operation and its field name, in the order the functions first need them.
    pub fields: Vec<(OpId, String)>,
    pub by_operation: BTreeMap<OpId, String>,
    /// The constructor's body.
    pub listing: Listing,
    pub count: OperationCount,
}

/// Everything one generated module holds.
pub struct Plan<'e> {
    pub equations: &'e Equations,
    pub graph: Graph<'e>,
    pub derived: DerivedPlan,
    pub functions: Vec<FunctionPlan>,
    /// The form `inverse_dynamics` was emitted from.
    pub inverse_dynamics: InverseDynamicsForm,
}

/// A function before its body is listed.
struct Outline {
    name: &'static str,
    doc: &'static str,
    order: Order,
    shape: Shape,
    outputs: Vec<(String, OpId)>,
    expanded: OperationCount,
}

impl<'e> Plan<'e> {
    pub fn new(equations: &'e Equations, settings: Settings) -> Plan<'e> {
        let mut graph = Graph::new(&equations.arena);
        let (outlines, form) = outline(&mut graph, equations, settings);
        let derived = hoist(&graph, equations, &outlines);
        let functions = outlines.into_iter().map(|o| list(&graph, equations, &derived, o)).collect();
        Plan { equations, graph, derived, functions, inverse_dynamics: form }
    }
}

/// Every function's outputs in the graph, and the form chosen for `inverse_dynamics`.
fn outline(graph: &mut Graph, equations: &Equations, settings: Settings) -> (Vec<Outline>, InverseDynamicsForm) {
    let names: Vec<&str> = equations.coordinates.iter().map(|c| c.name.as_str()).collect();
    let n = names.len();
    let upper: Vec<Id> = (0..n).flat_map(|j| (j..n).map(move |k| (j, k))).map(|(j, k)| equations.mass_matrix[j][k]).collect();
    let upper_labels: Vec<String> = (0..n).flat_map(|j| (j..n).map(move |k| (j, k))).map(|(j, k)| format!("mass_{}_{}", names[j], names[k])).collect();
    let per_coordinate = |prefix: &str| names.iter().map(|c| format!("{prefix}_{c}")).collect::<Vec<_>>();
    let convert = |graph: &mut Graph, ids: &[Id], labels: Vec<String>| -> Vec<(String, OpId)> {
        labels.into_iter().zip(ids).map(|(label, &id)| (label, graph.convert(id))).collect()
    };
    // The expanded forms first: the structured one marks its intermediates' operations as shared
    // values that later conversions do not merge into larger products.
    let mass_matrix = convert(graph, &upper, upper_labels);
    let bias = convert(graph, &equations.bias, per_coordinate("bias"));
    let gravity = convert(graph, &equations.gravity, per_coordinate("gravity"));
    let kinetic_energy = convert(graph, &[equations.kinetic_energy], vec!["kinetic_energy".to_owned()]);
    let potential_energy = convert(graph, &[equations.potential_energy], vec!["potential_energy".to_owned()]);
    let lagrange = convert(graph, &equations.generalized_forces, per_coordinate("generalized_force"));
    let kane = convert(graph, &equations.structured_generalized_forces, per_coordinate("generalized_force"));
    let cost = |graph: &Graph, outputs: &[(String, OpId)]| graph.count(&outputs.iter().map(|(_, o)| *o).collect::<Vec<_>>()).total();
    let form = match settings.inverse_dynamics {
        InverseDynamicsForm::Cheaper if cost(graph, &kane) <= cost(graph, &lagrange) => InverseDynamicsForm::Kane,
        InverseDynamicsForm::Cheaper => InverseDynamicsForm::Lagrange,
        chosen => chosen,
    };
    let inverse_dynamics = if form == InverseDynamicsForm::Kane { kane } else { lagrange };
    let expanded = |ids: &[Id]| expanded_count(&equations.arena, ids);
    let outlines = vec![
        Outline {
            name: "mass_matrix",
            doc: "The mass matrix `M(q) = ∂Q/∂q̈`, symmetric; entry units follow the coordinates (kg, kg·m, kg·m²).",
            order: Order::Positions,
            shape: Shape::SymmetricMatrix,
            outputs: mass_matrix,
            expanded: expanded(&upper),
        },
        Outline {
            name: "bias",
            doc: "The bias `h(q, q̇) = Q(q, q̇, q̈ = 0)`: velocity-dependent and gravity terms, so that `Q = M·q̈ + h`.",
            order: Order::Velocities,
            shape: Shape::Vector,
            outputs: bias,
            expanded: expanded(&equations.bias),
        },
        Outline {
            name: "gravity",
            doc: "The gravity vector `∂V/∂q`: the generalized forces that hold the mechanism still.",
            order: Order::Positions,
            shape: Shape::Vector,
            outputs: gravity,
            expanded: expanded(&equations.gravity),
        },
        Outline {
            name: "inverse_dynamics",
            doc: "The generalized force `Q_j = d/dt ∂L/∂q̇_j − ∂L/∂q_j` of every coordinate (N for lengths, N·m for angles).",
            order: Order::Accelerations,
            shape: Shape::Vector,
            outputs: inverse_dynamics,
            expanded: expanded(&equations.generalized_forces),
        },
        Outline {
            name: "kinetic_energy",
            doc: "The kinetic energy `T(q, q̇)` (J).",
            order: Order::Velocities,
            shape: Shape::Scalar,
            outputs: kinetic_energy,
            expanded: expanded(&[equations.kinetic_energy]),
        },
        Outline {
            name: "potential_energy",
            doc: "The potential energy `V(q)` of gravity (J), zero at the base origin.",
            order: Order::Positions,
            shape: Shape::Scalar,
            outputs: potential_energy,
            expanded: expanded(&[equations.potential_energy]),
        },
    ];
    (outlines, form)
}

/// The parameter-only operations at the boundary to state-dependent ones, in the order the
/// functions first reach them, each named by what it computes when that is short, else after the
/// nearest named value that needs it (`generalized_force_gamma_coefficient3`).
fn hoist(graph: &Graph, equations: &Equations, outlines: &[Outline]) -> DerivedPlan {
    let mut fields: Vec<(OpId, String)> = Vec::new();
    let mut by_operation = BTreeMap::new();
    let mut namer = Namer::new(["parameters"]);
    let mut counters: HashMap<String, usize> = HashMap::default();
    let mut visited = BTreeSet::new();
    for outline in outlines {
        for (label, output) in &outline.outputs {
            // Depth first, children in order, the context being the nearest named value.
            let mut stack = vec![(*output, label.clone())];
            while let Some((id, context)) = stack.pop() {
                if !visited.insert(id) {
                    continue;
                }
                if graph.is_constant(id) {
                    if !matches!(graph.op(id), Op::Number(_) | Op::Symbol(_)) {
                        let wanted = describe(graph, id, &|op| by_operation.get(&op).cloned())
                            .unwrap_or_else(|| numbered_as(&context, "coefficient", &mut counters));
                        let name = namer.fresh(&wanted);
                        by_operation.insert(id, name.clone());
                        fields.push((id, name));
                    }
                    continue;
                }
                let context = graph.derived_name(id).map_or(context, str::to_owned);
                for child in graph.children(id).into_iter().rev() {
                    stack.push((child, context.clone()));
                }
            }
        }
    }
    let boundary: Vec<OpId> = fields.iter().map(|(id, _)| *id).collect();
    let count = graph.count_all(&boundary);
    let taken = module_names(equations);
    let mut namer = Namer::new(taken.iter().map(String::as_str));
    let listing = Listing::new(graph, &fields.iter().map(|(id, name)| (name.clone(), *id)).collect::<Vec<_>>(), &ParametersOnly, &mut namer);
    DerivedPlan { fields, by_operation, listing, count }
}

/// The names a generated function's locals must not take: the module's constants and types.
fn module_names(equations: &Equations) -> Vec<String> {
    let mut names: Vec<String> = ["COORDINATE_COUNT", "COORDINATES", "Parameters", "Inputs", "DerivedParameters", "ComplexField", "RealField"]
        .map(str::to_owned)
        .to_vec();
    names.extend(equations.coordinates.iter().map(|c| c.name.to_uppercase()));
    names
}

/// One function's body and statistics.
fn list(graph: &Graph, equations: &Equations, derived: &DerivedPlan, outline: Outline) -> FunctionPlan {
    let taken = module_names(equations);
    let mut namer = Namer::new(taken.iter().map(String::as_str));
    let mut listing = Listing::new(graph, &outline.outputs, &Hoisted(&derived.by_operation), &mut namer);
    let labels: Vec<String> = outline.outputs.iter().map(|(label, _)| label.clone()).collect();
    if outline.shape == Shape::SymmetricMatrix {
        listing.bind_results(&labels, &mut namer);
    }
    let results: Vec<OpId> = outline.outputs.iter().map(|(_, o)| *o).collect();
    let reads_parameters = reaches_constant(graph, &results);
    let statistics = FunctionStatistics { name: outline.name.to_owned(), emitted: graph.count(&results), expanded: outline.expanded };
    FunctionPlan {
        name: outline.name,
        doc: outline.doc,
        order: outline.order,
        shape: outline.shape,
        labels,
        listing,
        reads_parameters,
        statistics,
    }
}

/// Whether `outputs` reach a parameter or a hoisted operation (anything constant but a number).
fn reaches_constant(graph: &Graph, outputs: &[OpId]) -> bool {
    let mut seen = BTreeSet::new();
    let mut stack = outputs.to_vec();
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        if graph.is_constant(id) {
            if !matches!(graph.op(id), Op::Number(_)) {
                return true;
            }
            continue;
        }
        stack.extend(graph.children(id));
    }
    false
}
