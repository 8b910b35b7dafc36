//! The models a binary serves: [`crate::export_fmi2!`] lists one
//! [`Factory`] per model, and `fmi2Instantiate` picks by GUID.

use crate::instance::{create, DynModel};
use crate::model::{InstantiateArgs, Model, ModelInfo, Variables};
use std::marker::PhantomData;

/// Makes instances of one model; the registry of a binary is a list of them.
pub trait Factory: Sync {
    fn info(&self) -> &'static ModelInfo;
    #[doc(hidden)]
    fn creator(&self) -> fn(&InstantiateArgs) -> Result<Box<dyn DynModel>, String>;
}

/// The [`Factory`] of model type `M`.
pub struct ModelFactory<M>(PhantomData<fn() -> M>);

impl<M> ModelFactory<M> {
    pub const NEW: Self = ModelFactory(PhantomData);
}

impl<M: Model> Factory for ModelFactory<M> {
    fn info(&self) -> &'static ModelInfo {
        <M::Vars as Variables>::model_info()
    }
    fn creator(&self) -> fn(&InstantiateArgs) -> Result<Box<dyn DynModel>, String> {
        create::<M>
    }
}
