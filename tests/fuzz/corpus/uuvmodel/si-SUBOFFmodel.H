#ifndef UUVMODEL_H
#define UUVMODEL_H // prevent errors if multiple #includes present
#ifndef SI // restored: lost with the start of the SI branch

const double I_z  = 0.001084*m4_ft4 ; // Nms^2    = I_zz =
const double I_xy = 0.0  ; // Nms^2    = I_yx
const double I_xz = 0.0  ; // Nms^2    = I_zx
const double I_yz = 0.0  ; // Nms^2    = I_zy

#undef    m4_ft4

                //      Centers of Gravity & Buoyancy
const double x_G  = 0.556  *0.3048; // m
const double y_G  = 0.0    *0.3048; // m
const double z_G  = 0.0    *0.3048; // m    Note CG below CB  Marco 0.5"
const double x_B  = 0.532094*0.3048; // m
const double y_B  = 0.0    *0.3048; // m
const double z_B  = -0.006669*0.3048; // m    CB at center of UUV

//      Additional hull characteristics      //

const double H    = 0.240792 ; // m    main hull height 9.50"

double revisedBuoyancy, revised_x_B;

double surface_length = 0.0; // distances (CB to surface) & (CB to nose)
                // along body axis
const double nose_length = (0.90 * L) / 2.0;

#else // (not SI) standard British units -----

const double Weight = 1556.2363 ; // lb    Weight  Submerged
const double Buoyancy= 1556.2363 ; // lb    Buoyancy Submerged

const double MBT_Weight = 0.0; // lb    Main Ballast Tanks fore+aft


const double L    = 14.2917 ; // ft    characteristic length

const double g    = 32.174 ; // ft/s^2    gravitational constant
const double rho  = 1.94 ; // slugs/ft^3 mass density of fresh water
const double m    = Weight / g ; // lb/ft-s^2    vehicle mass incl. free flood
                // = 48.369376

// Moments of inertia units normalized using perpendicular length 13.9792 ft
// rather than characteristic length L (Roddy p.3, Feldman p. 6)

#define L_n 13.9792
#define Lnorm(i) (i * 0.5 * rho * L_n * L_n * L_n * L_n * L_n)

                ; //      Inertia matrix coefficients

// new value I_x not found, verify
const double I_x  = Lnorm(0.000060); // lb-ft-sec^2    =I_xx

const double I_y  = Lnorm(0.001053); // lb-ft-sec^2    =I_yy
const double I_z  = Lnorm(0.001084); // lb-ft-sec^2    =I_zz

// no coupled inertial moments means that sail effects are missing
const double I_xy = Lnorm(0.0) ; // lb-ft-sec^2    =I_yx
const double I_xz = Lnorm(0.0) ; // lb-ft-sec^2    =I_zx
const double I_yz = Lnorm(0.0) ; // lb-ft-sec^2    =I_zy

// print values as comments here ***

#undef Lnorm(i)

// Model length = 14.292', body coordinate center (0,0,0) will be at
// midpoints (longitudinal = 14.292/2 = 7.146', vertical = 1.667/2 = 0.83')


// CG: x_G = 7.146 - 6.590 = 0.556'      (Figure 1 p. 9)
// CG: y_G = 0.0'                        (Figure 1 p. 9 not given)
// CG: z_G = 0.0'                        (Figure 1 p. 9)
// CB: x_B = 7.146 - 6.613906 = 0.532094' (Table 1c p. 14 LCB)
// CB: y_B = 0.0'                        (Table 1c p. 14 not given)
// CB: z_B = -0.006669'                  (Table 1c p. 14 VCB)

//          Centers of Gravity & Buoyancy
const double x_G = 0.532094 ; // ft      listed as 0.556
const double y_G = 0.0 ; // ft

// *** modification - z_G moved down from 0.0 for more adequate righting arm ***
const double z_G = 0.5 ; // ft      Note CG below CB

const double x_B = 0.532094 ; // ft      0.010416667
const double y_B = 0.0 ; // ft
const double z_B = -0.006669 ; // ft

// Thruster/propeller distances from centerlines. Note stern/port are negative.

const double x_bow_vertical = 0.0 ; // ft No thrusters!
const double x_stern_vertical = 0.0 ; // ft
const double x_bow_lateral = 0.0 ; // ft
const double x_stern_lateral = 0.0 ; // ft

const double y_port_propeller = 0.0 ; // ft Single propeller, on centerline
const double y_stbd_propeller = 0.0 ; // ft

// Rudder bow/stern distances from centerlines. 0.5 is all the way forward/aft.

const double x_rb = 0.0 * L; // proportional distance to bow (none!)


const double x_rs = -0.427 * L; // proportional distance to stern

//      Additional hull characteristics      //

const double H = 1.667 ; // ft      main hull diameter 1.667 ft

double revisedBuoyancy, revised_x_B;

double surface_length = 0.0; // distances (CB to surface) & (CB to nose)
// along body axis
const double nose_length = (0.90 * L) / 2.0;

const int THRUSTERS = FALSE; // are cross-body thrusters present?

#endif

//-----//
//      Surge equation of motion coefficients      //

// *** warning: no X_ coefficients found in Roddy reference for ARPA SUBOFF
const double X_u_dot = 0.0 ; // Linear force coefficients acting in
const double X_v_dot = 0.0 ; // the longitudinal body axis
const double X_w_dot = 0.0 ; // with respect to subscripted
const double X_p_dot = 0.0 ; // motion components
const double X_q_dot = 0.0 ; //
const double X_r_dot = 0.0 ; //

const double X_uu = 0.0 ; //
const double X_vv = 0.0 ; //
const double X_ww = 0.0 ; //
const double X_pp = 0.0 ; //
const double X_qq = 0.0 ; //


const double X_rr = 0.0 ;//

const double X_prop = 0.0 ;// X_prop "constant" no longer applicable

// plane surface drags not given, either 0 or estimated at 1/2 AUV effectiveness
// (same swag factor for other coefficients later)

const double X_uu_delta_b_delta_b = 0.0 ;// drag due to bow plane
const double X_uu_delta_s_delta_s = -1.018E-2/2.0 ;// drag due to stern plane
const double X_uu_delta_r_delta_r = -1.018E-2/2.0 ;// drag due to rudder
// single plane/rudder set

const double X_pr = 0.0 ;// (these aren't in Bahrke thesis model)
const double X_wq = 0.0 ;//
const double X_vp = 0.0 ;//
const double X_vr = 0.0 ;//

const double X_uq_delta_bow = 0.0 ;//
const double X_uq_delta_stern = 0.0 ;//
const double X_ur_delta_rudder = 0.0 ;//
const double X_uv_delta_rudder = 0.0 ;//
const double X_uw_delta_bow = 0.0 ;//
const double X_uw_delta_stern = 0.0 ;//

const double X_qdsn = 0.0 ;// no longer used in new model
const double X_wdsn = 0.0 ;// no longer used in new model
const double X_dsdsn = 0.0 ;// no longer used in new model

// we assume 5 knot max speed = 500 yds/3 min = 500 ft/min = 8.333 ft/sec
// we assume max rpm is 200

const double speed_per_rpm = 8.333 / 200.0 ;// steady state: 0.04166


// = (8.333 feet/sec) per 200 rpm

const double MAX_RPM      = 200.0 ;// single propeller only

// *** recheck this value:
const double C_d0  = 0.00778      ;// Cross-flow drag

//-----//
//      Sway equation of motion coefficients      //

const double Y_u_dot = 0.0 ;// Linear force coefficients acting in
const double Y_v_dot = -0.016186 ;// the athwartships body axis
const double Y_w_dot = 0.0 ;// with respect to subscripted
const double Y_p_dot = 0.0 ;// motion components
const double Y_q_dot = 0.0 ;//
const double Y_r_dot = -0.000398 ;// sign change??

const double Y_uu  = 0.0 ;//
const double Y_uv  = -0.027834 ;//
const double Y_uw  = 0.0 ;//
const double Y_up  = 0.0 ;//
const double Y_uq  = 0.0 ;//
const double Y_ur  = 0.005251 ;//

const double Y_uu_delta_rb = 0.0 ;// no bow rudder
const double Y_uu_delta_rs = 1.18E-2/2.0 ;//

const double Y_pq  = 0.0 ;// (these aren't in Bahrke thesis model)
const double Y_qr  = 0.0 ;//
const double Y_vq  = 0.0 ;//
const double Y_wp  = 0.0 ;//
const double Y_wr  = 0.0 ;//


const double Y_vw = 0.0 ;//

const double C_dy = 0.5 ;// Cross-flow drag

//-----//
// Heave equation of motion coefficients //

const double Z_u_dot = 0.0 ;// Linear force coefficients acting in
const double Z_v_dot = 0.0 ;// the vertical body axis
const double Z_w_dot = -0.014529 ;// with respect to subscripted
const double Z_p_dot = 0.0 ;// motion components
const double Z_q_dot = -0.000633 ;//
const double Z_r_dot = 0.0 ;//

const double Z_vv = 0.0 ;//
const double Z_uw = -0.013910 ;//
const double Z_up = 0.0 ;//
const double Z_uq = -0.007545 ;//
const double Z_rr = 0.0 ;//
const double Z_pp = 0.0 ;//

const double Z_uu_delta_b = 0.0 ;//
const double Z_uu_delta_s = -0.005603 ;//

const double Z_pr = 0.0 ;// (these aren't in Bahrke thesis model)
const double Z_vp = 0.0 ;//
const double Z_vr = 0.0 ;//

const double Z_qn = 0.0 ;// no longer used in new model
const double Z_wn = 0.0 ;// no longer used in new model
const double Z_dsn = 0.0 ;// no longer used in new model


const double C_dz = 0.5 ;// Cross-flow drag

//-----//
//      Roll equation of motion coefficients      //

const double K_u_dot = 0.0 ;// Angular force coefficient acting
const double K_v_dot = 0.0 ;// about the longitudinal body axis
const double K_w_dot = 0.0 ;// with respect to subscripted
const double K_p_dot = -2.4E-4 ;// motion components
      // NPS AUV value used since no SUBOFF value provided

const double K_q_dot = 0.0 ;//
const double K_r_dot = 0.0 ;//

const double K_uu = 0.0 ;//
const double K_uv = -0.000584 ;// NPS AUV is zero due to no sail.
      // SSN/SUBOFF negative due to keel
      // SDV-9 positive due to keel
const double K_uw = 0.0 ;//
const double K_up = -5.4E-3 ;// surge-related roll damping drag
      // NPS AUV value used since no SUBOFF value provided

const double K_uq = 0.0 ;//
const double K_ur = 0.0 ;//

const double K_uu_planes = 0.0 ;// (these aren't in Bahrke thesis model)
const double K_pq = 0.0 ;//
const double K_qr = 0.0 ;//
const double K_vq = 0.0 ;//
const double K_wp = 0.0 ;//
const double K_wr = 0.0 ;//
const double K_vw = 0.0 ;//

const double K_prop = 0.0 ;// K_prop "constant" no longer applicable
const double K_pn = 0.0 ;// no longer used in new model
const double K_pp = -2.02E-2 ;// test value for p-squared damping  
// static roll damping drag  
// NPS AUV value used since no SUBOFF value provided
const double K_p = K_pp/57.3 ;// estimate based on quadratic term  
// (K_pp) equivalent damping at 1 deg/sec
//-----//  
// Pitch equation of motion coefficients //
const double M_u_dot = 0.0 ;// Angular force coefficient acting  
const double M_v_dot = 0.0 ;// about the athwartships body axis  
const double M_w_dot = -0.000561 ;// with respect to subscripted  
const double M_p_dot = 0.0 ;// motion components  
const double M_q_dot = -0.000860 ;//  
const double M_r_dot = 0.0 ;//
const double M_uu = 0.0 ;//  
const double M_vv = 0.0 ;//  
const double M_uw = -0.010324 ;//  
const double M_pp = 0.0 ;//  
const double M_rr = 0.0 ;//
const double M_uq = -0.003702 ;// surge-related pitch damping drag ***
const double M_uu_delta_bow = 0.0 ;// no bow rudder

const double M_uu_delta_stern = - x_rs * Z_uu_delta_s / 2.0;
    //      note (-) Z_uu_delta_s
    //      = - 0.058085219

const double M_pr = 0.0 ; // (these aren't in Bahrke thesis model)
const double M_vp = 0.0 ; //
const double M_vr = 0.0 ; //
const double M_prop = 0.0 ; // M_prop "constant" no longer applicable

const double M_qn = 0.0 ; // no longer used in new model
const double M_wn = 0.0 ; // no longer used in new model
const double M_dsn = 0.0 ; // no longer used in new model

const double M_qq = -7.00E-3 ; // slightly larger than N_rr estimate
    // test value for q-squared
    // static pitch damping drag
    // estimated M_qq ~ K_pp * length / width
    // Torsiello ~ 0.005* 7.3' / 10.1" = .005

const double M_q = M_qq / 57.3; // estimate based on quadratic term
    // (M_qq) equivalent damping at 1 deg/sec

//-----//
//      Yaw equation of motion coefficients      //

const double N_u_dot = 0.0 ; // Angular force coefficient acting
const double N_v_dot = -0.000396 ; // about the vertical body axis
const double N_w_dot = 0.0 ; // with respect to subscripted
const double N_p_dot = 0.0 ; // motion components
const double N_q_dot = 0.0 ; //
const double N_r_dot = -0.000897 ; //


const double N_uu = 0.0 ;//
const double N_uv = -0.013648 ;// NPS AUV is zero!
const double N_uw = 0.0 ;//
const double N_up = 0.0 ;//
const double N_uq = 0.0 ;//
const double N_ur = -0.004444 ;// surge-related yaw damping drag

// N_uu_delta_rb and N_uu_delta_rs not symmetric due to different moment arms

const double N_uu_delta_rb = 0.0 ;// No bow rudder
const double N_uu_delta_rs = - x_rs * Y_uu_delta_rs / 2.0; //

const double N_prop = 0.0 ;// Normally 0.0 yaw moment due to paired
// counter-rotating propellers;
// *** however N_prop is not zero if propellor rpms are independent
// thus yaw equation of motion now has yaw moments due to propellers
// and N_prop "constant" is no longer applicable

// *** value needed to account for single propeller twisting force

const double N_pq = 0.0 ;// (these aren't in Bahrke thesis model)
const double N_qr = 0.0 ;//
const double N_vq = 0.0 ;//
const double N_wp = 0.0 ;//
const double N_wr = 0.0 ;//
const double N_vw = 0.0 ;//

const double N_rr = -5.48E-3 ;// Torsiello value p.113 adjusted for L^5
// correction; static yaw damping drag
// estimated N_rr ~ M_qq * height/ width
//           = .040 * 10.1" / 16.5"


//          = 0.005
// Torsiello: 0.005
// Healey:  N_rr ~ M_qq

// alternate N_rr = 2 * 2# * 1.92' / (rho/2 L^5 * r_max * r_max) => 0.0048473244
//          using r_max = 16 deg/sec Torsiello which is consistent

const double N_r  = N_rr / 57.3; // estimate based on quadratic term
// (N_rr) equivalent damping at 1 deg/sec

//-----//

// DEFINE THE LENGTH X, BREADTH bb, AND HEIGHT hh TERMS

const int cross_sections = 25;

// we must convert station coordinates (Roddy p. 16) to body coordinates
// center STATION value about zero then rescale to match actual size:
// (al units FEET)

#define STATION_TO_BODY(x) ((x - (20.4167/2.0)) * 14.2917 / 20.4167)

// Now a conversion function to convert B/B_x to feet (max diameter 1.667 ft)
// Note these values will be the same for hh and bb since SUBOFF is a cylinder

#define B_BX_TO_FEET(y) (y * 1.16667)

double xx [cross_sections] = {
    STATION_TO_BODY(0.0),
    STATION_TO_BODY(0.1),
    STATION_TO_BODY(0.2),
    STATION_TO_BODY(0.3),

STATION_TO_BODY(0.4),
STATION_TO_BODY(0.5),
STATION_TO_BODY(0.6),
STATION_TO_BODY(0.7),
STATION_TO_BODY(1.0),
STATION_TO_BODY(2.0),
STATION_TO_BODY(3.0),
STATION_TO_BODY(4.0),
STATION_TO_BODY(7.7143),
STATION_TO_BODY(10.0),
STATION_TO_BODY(15.1429),
STATION_TO_BODY(16.0),
STATION_TO_BODY(17.0),
STATION_TO_BODY(18.0),
STATION_TO_BODY(19.0),
STATION_TO_BODY(20.0),
STATION_TO_BODY(20.1),
STATION_TO_BODY(20.2),
STATION_TO_BODY(20.3),
STATION_TO_BODY(20.4),
STATION_TO_BODY(20.4167)
};
double hh [cross_sections] = {
B_BX_TO_FEET(0.00000),
B_BX_TO_FEET(0.29058),
B_BX_TO_FEET(0.39396),
B_BX_TO_FEET(0.46600),
B_BX_TO_FEET(0.52147),
B_BX_TO_FEET(0.56627),
B_BX_TO_FEET(0.60352),
B_BX_TO_FEET(0.63514),
B_BX_TO_FEET(0.70744),  
B_BX_TO_FEET(0.84713),  
B_BX_TO_FEET(0.94066),  
B_BX_TO_FEET(0.99282),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(0.97598),  
B_BX_TO_FEET(0.81910),  
B_BX_TO_FEET(0.55025),  
B_BX_TO_FEET(0.26835),  
B_BX_TO_FEET(0.11724),  
B_BX_TO_FEET(0.11243),  
B_BX_TO_FEET(0.10074),  
B_BX_TO_FEET(0.07920),  
B_BX_TO_FEET(0.03178),  
B_BX_TO_FEET(0.00000)  
};
// note identical since cylindrical
double bb [cross_sections] = {  
B_BX_TO_FEET(0.00000),  
B_BX_TO_FEET(0.29058),  
B_BX_TO_FEET(0.39396),  
B_BX_TO_FEET(0.46600),  
B_BX_TO_FEET(0.52147),  
B_BX_TO_FEET(0.56627),  
B_BX_TO_FEET(0.60352),  
B_BX_TO_FEET(0.63514),  
B_BX_TO_FEET(0.70744),  
B_BX_TO_FEET(0.84713),
B_BX_TO_FEET(0.94066),  
B_BX_TO_FEET(0.99282),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(1.00000),  
B_BX_TO_FEET(0.97598),  
B_BX_TO_FEET(0.81910),  
B_BX_TO_FEET(0.55025),  
B_BX_TO_FEET(0.26835),  
B_BX_TO_FEET(0.11724),  
B_BX_TO_FEET(0.11243),  
B_BX_TO_FEET(0.10074),  
B_BX_TO_FEET(0.07920),  
B_BX_TO_FEET(0.03178),  
B_BX_TO_FEET(0.00000)  
};
#undef STATION_TO_BODY(x)
#undef B_BX_TO_FEET(y)
//-----//
#endif // UUVMODEL_H
