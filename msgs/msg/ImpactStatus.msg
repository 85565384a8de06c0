# The ejecta and the landers' fate after the impact, published by the world every
# impact.ejecta_every steps and at the end of the run.
std_msgs/Header header
uint64 step
# tracers (and the mass they carry, kg) by outcome: not launched yet (the growing crater has not
# reached their launch radius), still flying, landed on the surface, escaped from the body
uint32 tracers_pending
uint32 tracers_in_flight
uint32 tracers_landed
uint32 tracers_escaped
float64 mass_pending_kg
float64 mass_in_flight_kg
float64 mass_landed_kg
float64 mass_escaped_kg
# landers lost to the impact (inside the crater, or destroyed by the momentum of the ejecta that
# came down on them: impact.damage_destroy_n_s_m2), lofted by the shaking, escaped
uint16[] landers_hit
uint16[] landers_lofted
uint16[] landers_escaped
# landers whose camera the dust on its lens obscured (impact.damage_camera_transmission), whose
# radio the ejecta damaged (impact.damage_radio_n_s_m2): hardware faults from then on
uint16[] landers_camera_obscured
uint16[] landers_radio_damaged
# by lander id: the ejecta that came down on each so far, mass (kg/m^2) and momentum (N s/m^2)
# per area facing the flow, and the share of light its camera lens still lets through
float64[] ejecta_fluence_kg_m2
float64[] ejecta_momentum_n_s_m2
float64[] camera_transmission
# science delivered to the mothership so far: records (camera, seismic, relayed through other
# landers), bytes, ejecta detections, and the distinct viewing sectors of camera records
uint64 records_delivered
uint64 camera_records_delivered
uint64 seismic_records_delivered
uint64 relayed_records_delivered
uint64 bytes_delivered
uint64 detections_delivered
uint8[] sectors_delivered
