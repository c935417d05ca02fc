pub mod functions_inc;
