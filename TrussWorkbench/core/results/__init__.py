"""What is measured on a solved truss: member, family and surface statistics and the report."""
