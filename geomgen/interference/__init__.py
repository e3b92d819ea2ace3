"""The interference sweep: python-fcl distance and collision over a phase grid, for any mechanism."""
