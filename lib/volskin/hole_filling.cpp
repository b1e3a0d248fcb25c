// placeholder, filled in by the close-holes work
