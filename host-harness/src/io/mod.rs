//! Files in and out: maps, pairs, plots, output files, run manifests, golden text.
//!
//! * [`bounded`]: reading a file no further than its header declares;
//! * [`maps`]: loading and saving map files with clear, one-line errors;
//! * [`pairs`]: the `qrrt reach` pairs files;
//! * [`output`]: atomic output files;
//! * [`plot`]: the helpers every figure shares;
//! * [`svg`]: map and tree drawings;
//! * [`shard`]: run manifests and `qrrt merge`;
//! * [`names`]: how settings are spelled in the manifests;
//! * [`ompl`]: OMPL's benchmark logs, one experiment per problem;
//! * [`voxels`]: Moving AI 3-D voxel maps and scenarios; [`voxel_svg`]: 3-D runs as projections;
//! * [`fixtures`]: golden-output text formats shared by the CLI and the regression tests;
//! * [`text`]: messages kept to one line.

pub mod bounded;
pub mod chain_svg;
pub mod fixtures;
pub mod maps;
pub mod names;
pub mod ompl;
pub mod ompl_chain;
pub mod ompl_voxel;
pub mod output;
pub mod pairs;
pub mod plot;
pub mod shard;
pub mod svg;
pub mod text;
pub mod voxel_svg;
pub mod voxels;
