# engine/eval: filled in by its issue
