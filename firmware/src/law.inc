; law.inc: Eq. (40) and the controllable-torch law (33), (34) as corrected in MODEL.md, (37),
; with sat(s / theta) (38), on one SIM_SENSOR: the operations of wmr_law_update in wmr_board.c,
; in the same order and the same Q8.24 format, so the results agree to a Q8.24 LSB or so
; (well below the wire's LSBs). Where the C core divides (wire units to Q8.24, the A/D counts to
; the potentiometers' values) the PIC multiplies by a constant of the generated table with 16
; more fraction bits (q_mul16): error below 2^-17 Q8.24 LSB per unit of the integer input.
;
; Trig terms: a table of the C core's polynomials, sin x = x (1 - x^2/6 (1 - x^2/20 (1 -
; x^2/42))) and 1 - cos x = x^2/2 (1 - x^2/12 (1 - x^2/30 (1 - x^2/56))) (x clamped to +-pi/2),
; one entry per rotary A/D count (law_trig). Against the true functions: |error| < 1e-7 for
; |x| <= 0.5236 rad (the rotary potentiometer's +-30 deg), < 2e-4 at pi/2 (the truncation terms
; x^9/9! and x^10/10!; README.md); the table adds nothing but, for e3 < 0, the C core's rounding
; of ties (one Q8.24 LSB, 6e-8, on an exact tie).
;
; Input: the SIM_SENSOR payload at rxbuf+4. Output: the law's variables WRSP, WLSP, LDOT, S1, S2,
; E1, E2, E3 (Q8.24, banks 2/3).
        list r=dec

; MA = a signed / unsigned 16-bit field of the received frame.
LD16S   macro fld
        bcf     STATUS, RP1
        movf    fld+0, w
        bsf     STATUS, RP1
        movwf   MA+0
        bcf     STATUS, RP1
        movf    fld+1, w
        bsf     STATUS, RP1
        movwf   MA+1
        clrf    MA+2
        btfsc   MA+1, 7
        decf    MA+2, f                 ; 0xFF for a negative value (no branch: see law)
        movf    MA+2, w
        movwf   MA+3
        endm
LD16U   macro fld
        bcf     STATUS, RP1
        movf    fld+0, w
        bsf     STATUS, RP1
        movwf   MA+0
        bcf     STATUS, RP1
        movf    fld+1, w
        bsf     STATUS, RP1
        movwf   MA+1
        clrf    MA+2
        clrf    MA+3
        endm

; MA = (2 raw - adc_max) * scale >> 16 (the C core's dequantise).
DEQUANT macro fld, scale
        LD16U   fld
        bcf     STATUS, C
        rlf     MA+0, f
        rlf     MA+1, f
        LDBK    K_ADC_MAX
        call    q_sub
        LDBK    scale
        call    q_mul16
        endm

; MA = sw(MA): sat(s / theta) (38), or sgn(s) when the scenario's switching is sign.
q_switch:
        if K_USE_SIGN
        btfsc   MA+3, 7
        goto    qs_neg
        movf    MA+0, w
        iorwf   MA+1, w
        iorwf   MA+2, w
        iorwf   MA+3, w
        btfsc   STATUS, Z
        return                          ; sgn(0) = 0
        LDAK    K_ONE
        return
qs_neg:
        LDAK    K_ONE
        NEG32   MA
        return
        else
        LDBK    K_INV_THETA
        QMULC   K_INV_THETA
        CLAMPK  K_ONE
        return
        endif

; 1 - MA -> MA
ONE_MINUS macro
        movf    MA+0, w
        movwf   MB+0
        movf    MA+1, w
        movwf   MB+1
        movf    MA+2, w
        movwf   MB+2
        movf    MA+3, w
        movwf   MB+3
        LDAK    K_ONE
        call    q_sub
        endm

; W = the program word (a retlw) at tb_h:tb_l. PCLATH is left on the table's page: the caller
; sets it back (TREAD).
tbl_read:
        movf    tb_h, w
        movwf   PCLATH
        movf    tb_l, w
        movwf   PCL

; W = byte of the trig table at base + the entry index ti_h:ti_l; PCLATH back to page 1.
TREAD   macro base
        movlw   low (base)
        addwf   ti_l, w
        movwf   tb_l
        movlw   high (base)
        btfsc   STATUS, C
        addlw   1
        addwf   ti_h, w
        movwf   tb_h
        call    tbl_read
        bsf     PCLATH, 3               ; page 1 again (PCLATH = 0x08)
        bcf     PCLATH, 4
        endm

; SIN = sin(E3), OMC = 1 - cos(E3), by the table the build generates from the C core's
; wmr_q24_sin and wmr_q24_one_minus_cos (trig_table.inc): e3 comes from the rotary pot's 10-bit
; count, so each of its 1024 values has its entry. Counts 512 + i give e3 = (2 i + 1) h / 1023 > 0
; (entry i); counts 511 - i give -e3 (entry i: sin by odd symmetry, 1 - cos by even symmetry).
law_trig:
        bcf     STATUS, RP1
        movf    rxbuf+6, w
        bsf     STATUS, RP1
        movwf   ti_l
        bcf     STATUS, RP1
        movf    rxbuf+7, w
        bsf     STATUS, RP1
        movwf   ti_h                    ; the count, 0 .. 1023
        clrf    tsign
        btfsc   ti_h, 1
        goto    lt_index                ; >= 512: i = count - 512
        comf    ti_l, f                 ; < 512: i = 511 - count = (~count) & 0x1FF
        comf    ti_h, f
        bsf     tsign, 7
lt_index:
        movlw   1
        andwf   ti_h, f
        TREAD   trig_s
        movwf   SIN+0
        TREAD   trig_s + 512
        movwf   SIN+1
        TREAD   trig_s + 1024
        movwf   SIN+2
        clrf    SIN+3
        TREAD   trig_o
        movwf   MA+0
        TREAD   trig_o + 512
        movwf   MA+1
        TREAD   trig_o + 1024
        movwf   MA+2
        clrf    MA+3
        STA     OMC
        btfss   tsign, 7
        return
        LDA     SIN
        NEG32   MA
        STA     SIN
        return

; The law's output in wire units (wmr_law_to_wire): OUTW = 8 little-endian int16, the order of
; BOARD_SETPOINT (wheels 1e-3 rad/s, l-dot 2e-6 m/s, s1 1e-4 m/s, s2 1e-3 rad/s, e1 e2 1e-5 m,
; e3 1e-4 rad), each the variable times its per-unit count, rounded, clamped to int16.
WIRE16  macro v, per_unit, slot
        LDA     v
        LDBK    per_unit
        QMULC   per_unit
        call    clamp16
        movf    MA+0, w
        bsf     STATUS, RP0
        movwf   OUTW + 2 * slot
        bcf     STATUS, RP0
        movf    MA+1, w
        bsf     STATUS, RP0
        movwf   OUTW + 2 * slot + 1
        bcf     STATUS, RP0
        endm
; Entered and left in bank 0.
law_to_wire:
        bsf     STATUS, RP1
        WIRE16  WRSP, 1000, 0
        WIRE16  WLSP, 1000, 1
        WIRE16  LDOT, 500000, 2
        WIRE16  S1, 10000, 3
        WIRE16  S2, 1000, 4
        WIRE16  E1, 100000, 5
        WIRE16  E2, 100000, 6
        WIRE16  E3, 10000, 7
        bcf     STATUS, RP1
        return

; Entered and left in bank 0; runs in bank 2. Straight-line code (calls, no goto): it may run
; on past 0x1000 into page 2 with PCLATH still on page 1, where every routine it calls is
; (wmr_board.asm checks that it starts in page 1 and that everything it calls precedes it).
law:
        bsf     STATUS, RP1
        ; Inputs in SI, Q8.24.
        LD16S   rxbuf+8
        LDBK    K_INV_1000
        call    q_mul16
        STA     ZR                      ; right wheel speed [rad/s]
        LD16S   rxbuf+10
        LDBK    K_INV_1000
        call    q_mul16
        STA     ZL
        LD16U   rxbuf+12
        LDBK    K_INV_100000
        call    q_mul16
        STA     LL                      ; torch length l [m]
        LD16S   rxbuf+14
        LDBK    K_INV_10000
        call    q_mul16
        STA     OMR                     ; omega_r [rad/s]
        ; Eq. (40): e1 = -r_s sin e3, e2 = (l_s - l) - r_s (1 - cos e3), e3 from the rotary pot.
        DEQUANT rxbuf+4, K_LIN_SCALE
        STA     LIN
        DEQUANT rxbuf+6, K_ANG_SCALE
        STA     E3
        call    law_trig
        LDA     OMC
        ONE_MINUS
        STA     COS
        LDA     SIN
        LDBK    K_ROLLER
        QMULC   K_ROLLER
        NEG32   MA
        STA     E1
        QMULK   TT, OMC, K_ROLLER
        QSUB    E2, LIN, TT
        ; (14): v = r/2 (z_r + z_l), omega = r/(2b) (z_r - z_l).
        QADD    TT, ZR, ZL
        QMULK   V, TT, K_R_HALF
        QSUB    TT, ZR, ZL
        QMULK   OMG, TT, K_R_HALF_B
        ; (37): l-dot = nu_r sin e3 + k22 e2 - e1 omega.
        QMULK   NUSIN, SIN, K_NU_R
        QMUL    E1W, E1, OMG
        QMULK   TT, E2, K_K22
        QADD    TT, NUSIN, TT
        QSUB    LDOT, TT, E1W
        ; (19): e1-dot = -v + (e2 + l) omega + nu_r cos e3; e3-dot = omega_r - omega.
        QADD    E2L, E2, LL
        QMUL    TT, E2L, OMG
        QSUB    TT, TT, V
        QMULK   TU, COS, K_NU_R
        QADD    E1D, TT, TU
        QSUB    E3D, OMR, OMG
        ; (33): s1 = e1-dot + k1 e1, s2 = e3-dot + k3 e3.
        QMULK   TT, E1, K_K1
        QADD    S1, E1D, TT
        QMULK   TT, E3, K_K3
        QADD    S2, E3D, TT
        ; (34), MODEL.md: u2 = q2 s2 + p2 sw(s2) + k3 e3-dot.
        QMULK   TT, S2, K_Q2
        LDA     S2
        call    q_switch
        LDBK    K_P2
        QMULC   K_P2
        STA     TU
        QADD    TT, TT, TU
        QMULK   TU, E3D, K_K3
        QADD    U2, TT, TU
        ; u1 = q1 s1 + p1 sw(s1) + (nu_r sin e3 - e1 omega) omega + (e2 + l) omega-dot
        ;      - nu_r e3-dot sin e3 + k1 e1-dot
        QMULK   TT, S1, K_Q1
        LDA     S1
        call    q_switch
        LDBK    K_P1
        QMULC   K_P1
        STA     TU
        QADD    TT, TT, TU
        QSUB    TU, NUSIN, E1W
        QMUL    TU, TU, OMG
        QADD    TT, TT, TU
        QMUL    TU, E2L, U2
        QADD    TT, TT, TU
        QMULK   TU, E3D, K_NU_R
        QMUL    TU, TU, SIN
        QSUB    TT, TT, TU
        QMULK   TU, E1D, K_K1
        QADD    U1, TT, TU
        ; Wheel set-points z_sp = z + T u period, T = [[1/r, b/r], [1/r, -b/r]].
        QMULK   LN, U1, K_DT_OVER_R
        QMULK   AN, U2, K_B_DT_OVER_R
        QADD    TT, LN, AN
        QADD    WRSP, ZR, TT
        QSUB    TT, LN, AN
        QADD    WLSP, ZL, TT
        bcf     STATUS, RP1
        return

