# engine/augment: filled in by its issue
