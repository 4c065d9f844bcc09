# The defaults, unchanged: the row every other candidate is compared with.
{}
