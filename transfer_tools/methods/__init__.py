"""The paper's transfer algorithms, one module each (Taylor & Stone 2007): Complexification,
Offline RT value->value (2a), value->policy (2b), policy->value (2c), policy->policy, task
transfer (2d); their registry, the value fit and inter-task mappings they share, and one
transfer run."""
