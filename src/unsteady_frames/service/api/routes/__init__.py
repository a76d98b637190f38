"""HTTP endpoints, one router module per resource (analyses, figures, errata, examples, health)."""
