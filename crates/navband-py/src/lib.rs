//! navband for Python: the library's types behind a numpy-first API. Conversions only — every
//! behaviour (planning, tracking, the navigator, the simulator) is the Rust library's. Every
//! planning call releases the GIL.

mod conv;
mod err;
mod global;
mod local;
mod map;
mod nav;
mod obstacle;
mod sim;
mod track;

use pyo3::prelude::*;

/// The native module `navband._navband`; `navband/__init__.py` re-exports it.
#[pymodule]
fn _navband(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // The resource limits from NAVBAND_LIMIT_<NAME>, as the CLI takes them.
    navband::limits::apply_env().map_err(err::bad_input)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NavbandError", py.get_type::<err::NavbandError>())?;
    m.add("PlanningError", py.get_type::<err::PlanningError>())?;
    m.add_class::<map::Map>()?;
    m.add_class::<map::Costmap>()?;
    m.add_class::<map::DistanceField>()?;
    m.add_class::<global::GlobalPlanner>()?;
    m.add_class::<global::GlobalPlan>()?;
    m.add_class::<obstacle::Obstacle>()?;
    m.add_class::<local::TebPlanner>()?;
    m.add_class::<local::HomotopyPlanner>()?;
    m.add_class::<local::Band>()?;
    m.add_class::<track::Tracker>()?;
    m.add_class::<track::Track>()?;
    m.add_class::<nav::Navigator>()?;
    m.add_class::<nav::Command>()?;
    m.add_function(wrap_pyfunction!(local::load_teb_yaml, m)?)?;
    m.add_function(wrap_pyfunction!(local::teb_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(track::predict, m)?)?;
    m.add_function(wrap_pyfunction!(track::predict_benchmark, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run, m)?)?;
    m.add_function(wrap_pyfunction!(sim::batch, m)?)?;
    m.add_function(wrap_pyfunction!(sim::crowd, m)?)?;
    m.add_function(wrap_pyfunction!(sim::summarize, m)?)?;
    m.add_function(wrap_pyfunction!(sim::random_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(sim::scenario_files, m)?)?;
    m.add_function(wrap_pyfunction!(sim::scenario_toml, m)?)?;
    m.add_function(wrap_pyfunction!(sim::bench_teb_cycles, m)?)?;
    m.add_function(wrap_pyfunction!(set_limit, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    Ok(())
}

/// Sets a resource limit for the rest of the process, e.g. `set_limit("map-cells", "1e8")`
/// (what `navband --limit NAME=VALUE` does; `limits()` lists the names). ValueError names what
/// was wrong.
#[pyfunction]
fn set_limit(name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let value = value.str()?.to_string();
    let (limit, v) = navband::limits::parse_setting("set_limit", &format!("{name}={value}")).map_err(err::bad_input)?;
    limit.set(v);
    Ok(())
}

/// Every resource limit's value in force, by name.
#[pyfunction]
fn limits() -> std::collections::BTreeMap<&'static str, u64> {
    navband::limits::Limit::ALL
        .iter()
        .map(|l| (l.name(), l.get()))
        .collect()
}
