# The robot's footprint touched an obstacle and motion was stopped (simulator or bumper driver).
Header header       # frame_id: base_link
float64 bearing     # direction of the contact point in base_link, rad (REP 103)
string obstacle     # what was touched: "wall" or "object"
