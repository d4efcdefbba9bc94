"""The quadruped's whole-body layer above its twelve HDU controllers (see `whole_body`)."""
