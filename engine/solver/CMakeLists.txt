# engine/solver: filled in by its issue
