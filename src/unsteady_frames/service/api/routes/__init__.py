"""HTTP endpoints, one router module per resource."""
