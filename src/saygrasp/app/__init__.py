"""The product: what a user runs (output folders, run records, ...), built on the stages."""
